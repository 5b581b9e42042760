// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Runs studies: one run per (study, seed), every case of every run as one unit of work on a
/// pool of threads. Each case draws its random numbers from streams keyed by the seed (see
/// core/random_stream.h) and is computed by the same code whichever thread takes it, so the
/// results are bit-identical for every thread count.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/study/loaded_study.h"
#include "core/study.h"

namespace koopinv::app {

struct RunRequest {
  const LoadedStudy* study = nullptr;
  std::uint64_t seed = 1;
};

struct RunResult {
  const LoadedStudy* study = nullptr;
  std::uint64_t seed = 1;
  /// The entries of every case in order: one per (case, test reference).
  std::vector<CaseResult> cases;
  /// Per entry: its case's index in study->study.cases, and its test reference's index.
  std::vector<std::size_t> caseOf, referenceOf;
  double computeSeconds = 0.0;  ///< summed over the run's cases
  /// From the start of the run's first case to the end of its last.
  std::chrono::system_clock::time_point started, finished;
};

/// Called after each case with the number of cases done and the total, from the worker
/// threads, one call at a time.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Computes every run; `threads` >= 1. A failure inside core is rethrown (internal failure).
std::vector<RunResult> executeRuns(const std::vector<RunRequest>& requests, int threads,
                                   const ProgressCallback& progress = {});

}  // namespace koopinv::app
