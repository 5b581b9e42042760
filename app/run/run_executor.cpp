// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/run_executor.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>

namespace koopinv::app {
namespace {

/// One case of one run, computed by a body of the pool.
struct Unit {
  std::size_t run, slot, index;  ///< request, position among the request's cases, case index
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

  /// Records a finished case and hands over every run that is now next in order and complete.
  void finish(const Unit& unit, CaseOutcome&& outcome) {
    const std::lock_guard<std::mutex> lock(mutex_);
    outcomes_[unit.run][unit.slot] = std::move(outcome);
    --remaining_[unit.run];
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

void executeRuns(const std::vector<RunRequest>& requests, WorkPool& pool, const CompletedCallback& completed,
                 const ProgressCallback& progress) {
  std::vector<std::vector<std::size_t>> cases(requests.size());
  std::vector<Unit> units;
  for (std::size_t r = 0; r < requests.size(); ++r) {
    cases[r] = caseIndices(requests[r]);
    for (std::size_t slot = 0; slot < cases[r].size(); ++slot) units.push_back({r, slot, cases[r][slot]});
  }
  Collector collector(requests, cases, completed);
  std::mutex progressMutex;
  std::size_t done = 0;
  try {
    // Runs without cases (a shard's share of them is empty) are complete before any work.
    collector.handOverReady();
    pool.forEach(units.size(), [&](std::size_t u) {
      const Unit unit = units[u];
      CaseOutcome outcome;
      outcome.started = std::chrono::system_clock::now();
      const auto start = std::chrono::steady_clock::now();
      const CaseSpec& spec = requests[unit.run].study->study.cases[unit.index];
      outcome.entries = runCase(spec, requests[unit.run].seed, &pool);
      outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      outcome.finished = std::chrono::system_clock::now();
      collector.finish(unit, std::move(outcome));
      if (progress) {
        const std::lock_guard<std::mutex> lock(progressMutex);
        progress(++done, units.size());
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
