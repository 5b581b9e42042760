// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/run_executor.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>

namespace koopinv::app {
namespace {

/// One nest of one run (core/study.h caseNests: cases that differ only in M, or a case alone),
/// computed by a body of the pool.
struct Unit {
  std::size_t run;
  std::vector<std::size_t> positions, indices;  ///< per member: position among the request's cases, case index
};

struct CaseOutcome {
  std::vector<CaseResult> entries;
  double seconds = 0.0;
  std::chrono::system_clock::time_point started, finished;
};

/// The runs being computed: each run's case outcomes until its last case is done, then handed
/// over in request order.
class Collector {
 public:
  Collector(const std::vector<RunRequest>& requests, const std::vector<std::vector<std::size_t>>& cases,
            const CompletedCallback& completed)
      : requests_(requests), cases_(cases), completed_(completed), outcomes_(requests.size()), remaining_(requests.size()) {
    for (std::size_t r = 0; r < requests.size(); ++r) {
      outcomes_[r].resize(cases[r].size());
      remaining_[r] = cases[r].size();
    }
    handedOver_.assign(requests.size(), false);
  }

  /// Records the finished cases of a unit (one outcome per member) and hands over every run
  /// that is now next in order and complete.
  void finish(const Unit& unit, std::vector<CaseOutcome>&& outcomes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t k = 0; k < unit.positions.size(); ++k) outcomes_[unit.run][unit.positions[k]] = std::move(outcomes[k]);
    remaining_[unit.run] -= unit.positions.size();
    handOverNext();
  }

  /// Hands over the runs that are next in order and complete (runs without cases at the start).
  void handOverReady() {
    const std::lock_guard<std::mutex> lock(mutex_);
    handOverNext();
  }

  /// After a cancellation: the complete runs not yet handed over, in order, past the gaps of
  /// the incomplete ones.
  void handOverCompleted() {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (; next_ < requests_.size(); ++next_)
      if (remaining_[next_] == 0 && !handedOver_[next_]) handOver(next_);
  }

 private:
  void handOverNext() {
    while (next_ < requests_.size() && remaining_[next_] == 0) handOver(next_++);
  }

  void handOver(std::size_t r) {
    RunResult result;
    result.study = requests_[r].study;
    result.seed = requests_[r].seed;
    std::vector<std::optional<CaseOutcome>>& outcomes = outcomes_[r];
    for (std::size_t slot = 0; slot < outcomes.size(); ++slot) {
      CaseOutcome& outcome = *outcomes[slot];
      for (std::size_t q = 0; q < outcome.entries.size(); ++q) {
        result.cases.push_back(std::move(outcome.entries[q]));
        result.caseOf.push_back(cases_[r][slot]);
        result.referenceOf.push_back(q);
      }
      result.computeSeconds += outcome.seconds;
      result.started = slot == 0 ? outcome.started : std::min(result.started, outcome.started);
      result.finished = slot == 0 ? outcome.finished : std::max(result.finished, outcome.finished);
    }
    if (outcomes.empty()) result.started = result.finished = std::chrono::system_clock::now();
    outcomes.clear();
    outcomes.shrink_to_fit();  // the run's series leave with it
    handedOver_[r] = true;
    completed_(std::move(result));
  }

  const std::vector<RunRequest>& requests_;
  const std::vector<std::vector<std::size_t>>& cases_;
  const CompletedCallback& completed_;
  std::vector<std::vector<std::optional<CaseOutcome>>> outcomes_;
  std::vector<std::size_t> remaining_;
  std::vector<bool> handedOver_;
  std::size_t next_ = 0;
  std::mutex mutex_;
};

}  // namespace

std::vector<std::size_t> caseIndices(const RunRequest& request) {
  if (!request.allCases) return request.cases;
  std::vector<std::size_t> all(request.study->study.cases.size());
  for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
  return all;
}

std::vector<std::vector<std::size_t>> caseNests(const RunRequest& request) {
  return koopinv::caseNests(request.study->study.cases, caseIndices(request));
}

void executeRuns(const std::vector<RunRequest>& requests, WorkPool& pool, const CompletedCallback& completed,
                 const ProgressCallback& progress) {
  std::vector<std::vector<std::size_t>> cases(requests.size());
  std::vector<Unit> units;
  std::size_t total = 0;
  for (std::size_t r = 0; r < requests.size(); ++r) {
    cases[r] = caseIndices(requests[r]);
    total += cases[r].size();
    for (std::vector<std::size_t>& nest : koopinv::caseNests(requests[r].study->study.cases, cases[r])) {
      Unit unit{r, {}, {}};
      for (const std::size_t c : nest)
        unit.positions.push_back(static_cast<std::size_t>(std::lower_bound(cases[r].begin(), cases[r].end(), c) - cases[r].begin()));
      unit.indices = std::move(nest);
      units.push_back(std::move(unit));
    }
  }
  Collector collector(requests, cases, completed);
  std::mutex progressMutex;
  std::size_t done = 0;
  try {
    // Runs without cases (a shard's share of them is empty) are complete before any work.
    collector.handOverReady();
    pool.forEach(units.size(), [&](std::size_t u) {
      const Unit& unit = units[u];
      const auto started = std::chrono::system_clock::now();
      const auto start = std::chrono::steady_clock::now();
      std::vector<std::vector<CaseResult>> entries =
          runNest(requests[unit.run].study->study.cases, unit.indices, requests[unit.run].seed, CaseOptions{&pool});
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const auto finished = std::chrono::system_clock::now();
      // The members of a nest were computed together: each is given an equal share of its time.
      std::vector<CaseOutcome> outcomes(entries.size());
      for (std::size_t k = 0; k < entries.size(); ++k)
        outcomes[k] = CaseOutcome{std::move(entries[k]), seconds / static_cast<double>(entries.size()), started, finished};
      collector.finish(unit, std::move(outcomes));
      if (progress) {
        const std::lock_guard<std::mutex> lock(progressMutex);
        done += unit.indices.size();
        progress(done, total);
      }
    });
  } catch (const Cancelled&) {
    collector.handOverCompleted();
    throw;
  }
}

std::vector<RunResult> executeRuns(const std::vector<RunRequest>& requests, int threads, const ProgressCallback& progress) {
  WorkPool pool(threads > 1 ? threads : 1);
  std::vector<RunResult> runs;
  executeRuns(requests, pool, [&](RunResult&& run) { runs.push_back(std::move(run)); }, progress);
  return runs;
}

}  // namespace koopinv::app
