// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Runs studies: one run per (study, seed). Every nest of every run (core/study.h caseNests: the
/// cases that differ only in M, computed together from one simulation of the largest M, or a case
/// alone) is one unit of work on a pool of threads (core/work_pool.h), and a nest with many
/// experiments spreads its blocks of experiments over the same pool. Each case draws its random numbers from streams keyed by the
/// seed (core/random_stream.h) and is computed by the same code whichever thread takes it, so
/// the results are bit-identical for every thread count.
///
/// A run is handed over (`completed`) as soon as its last case is done, in the order of the
/// requests, so that it can be stored and printed while later runs are still computed. A shard
/// of a study computes only some cases of a run (RunRequest::cases, whole nests); its result
/// holds those.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "app/study/loaded_study.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace koopinv::app {

struct RunRequest {
  const LoadedStudy* study = nullptr;
  std::uint64_t seed = 1;
  /// The cases to compute, indices into study->study.cases in increasing order; every case of
  /// the study when `allCases`.
  bool allCases = true;
  std::vector<std::size_t> cases;
};

/// The indices of the cases `request` computes: `cases`, or every case of its study.
std::vector<std::size_t> caseIndices(const RunRequest& request);

/// The nests of the cases `request` computes (core/study.h caseNests of caseIndices), the units
/// of work: cases that differ only in M are computed together.
std::vector<std::vector<std::size_t>> caseNests(const RunRequest& request);

struct RunResult {
  const LoadedStudy* study = nullptr;
  std::uint64_t seed = 1;
  /// The entries of every computed case in order: one per (case, test reference).
  std::vector<CaseResult> cases;
  /// Per entry: its case's index in study->study.cases, and its test reference's index.
  std::vector<std::size_t> caseOf, referenceOf;
  double computeSeconds = 0.0;  ///< summed over the run's cases
  /// From the start of the run's first case to the end of its last.
  std::chrono::system_clock::time_point started, finished;
};

/// Called after each nest with the number of cases done and the total, from the worker
/// threads, one call at a time.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Called with each complete run, in the order of the requests, one call at a time, from
/// whichever thread finished the run's last case. What it throws stops the work and is
/// rethrown by executeRuns.
using CompletedCallback = std::function<void(RunResult&& run)>;

/// Computes every run on `pool`, handing each to `completed` as it completes. A failure inside
/// core is rethrown once the cases in progress have stopped; when the pool is cancelled
/// (pool.cancel()), the runs completed so far are handed over, in order, and executeRuns throws
/// Cancelled. A request with no cases completes at once with no entries.
void executeRuns(const std::vector<RunRequest>& requests, WorkPool& pool, const CompletedCallback& completed,
                 const ProgressCallback& progress = {});

/// The runs computed on a pool of `threads` and returned together (tests, benchmarks).
std::vector<RunResult> executeRuns(const std::vector<RunRequest>& requests, int threads,
                                   const ProgressCallback& progress = {});

}  // namespace koopinv::app
