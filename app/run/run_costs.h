// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What each run of an invocation costs, estimated from the study before anything is computed
/// (core/cost.h per case): plant experiments, simulated experiment-steps, peak memory and the
/// bytes the database will store. `koopinv run --check` prints it; `koopinv run` refuses a run
/// whose peak exceeds half of the memory available, or whose stored series exceed 2 GiB, unless
/// --allow-large.
///
/// The peak of a run: the results of all its cases (held until the run is stored), twice while
/// it is stored (the stored form is a copy; once with --no-store), plus the working memory of the
/// units computed at once, the nests (cases that differ only in M, computed together; a case
/// alone; core/cost.h estimateNestCost): the largest nest with every thread, and threads - 1 more
/// nests of one thread each.

#include <cstdint>
#include <string>
#include <vector>

#include <QJsonArray>
#include <QString>

#include "app/run/run_executor.h"

namespace koopinv::app {

struct RunCost {
  QString study;
  std::uint64_t seed = 0;
  std::int64_t experiments = 0, steps = 0, peakBytes = 0, storedBytes = 0;
  /// The study-file field behind the largest term of the peak (or of the stored bytes, when
  /// those are the problem) and that term in words; the case it belongs to.
  QString field, driver, caseLabel;
  std::int64_t storedSeriesBytes = 0;  ///< the stored series alone (0 when nothing is stored)
};

/// One estimate per request, for a pool of `threads`; `storing`: the runs are stored (copied
/// once more while they are, and their series count against the 2 GiB).
std::vector<RunCost> estimateRunCosts(const std::vector<RunRequest>& requests, int threads, bool storing);

/// The memory koopinv may use: the smaller of the physical memory and the cgroup's limit
/// (memory.max, v2, of this process's cgroup and its parents; memory.limit_in_bytes, v1), or
/// $KOOPINV_MEMORY (bytes, or with a suffix K, M, G) when it is set.
std::int64_t availableMemory();

/// "1.5 GiB", "12 MiB", "900 B".
QString byteText(double bytes);

/// One line per run, for stderr.
QString costsText(const std::vector<RunCost>& costs, std::int64_t available);

/// [{study, seed, experiments, steps, peak_bytes, stored_bytes}]
QJsonArray costsJson(const std::vector<RunCost>& costs);

/// Throws InputError for the first run whose peak exceeds available / 2 or whose stored series
/// exceed 2 GiB; the message names the field that drives the cost and the figure.
void refuseLargeRuns(const std::vector<RunCost>& costs, std::int64_t available);

}  // namespace koopinv::app
