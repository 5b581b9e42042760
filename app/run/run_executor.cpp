// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/run_executor.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace koopinv::app {

std::vector<RunResult> executeRuns(const std::vector<RunRequest>& requests, int threads,
                                   const ProgressCallback& progress) {
  struct Unit {
    std::size_t run, index;
  };
  std::vector<RunResult> results(requests.size());
  std::vector<std::vector<std::vector<CaseResult>>> entries(requests.size());
  std::vector<Unit> units;
  struct Timing {
    double seconds = 0.0;
    std::chrono::system_clock::time_point started, finished;
  };
  std::vector<std::vector<Timing>> timings(requests.size());
  for (std::size_t r = 0; r < requests.size(); ++r) {
    const std::size_t count = requests[r].study->study.cases.size();
    results[r].study = requests[r].study;
    results[r].seed = requests[r].seed;
    entries[r].resize(count);
    timings[r].assign(count, Timing{});
    for (std::size_t c = 0; c < count; ++c) units.push_back({r, c});
  }

  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  std::mutex progressMutex;
  std::size_t done = 0;
  const auto work = [&] {
    for (std::size_t u = next++; u < units.size(); u = next++) {
      const Unit unit = units[u];
      try {
        Timing& timing = timings[unit.run][unit.index];
        timing.started = std::chrono::system_clock::now();
        const auto start = std::chrono::steady_clock::now();
        const CaseSpec& spec = requests[unit.run].study->study.cases[unit.index];
        entries[unit.run][unit.index] = runCase(spec, requests[unit.run].seed);
        timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        timing.finished = std::chrono::system_clock::now();
        if (progress) {
          const std::lock_guard<std::mutex> lock(progressMutex);
          progress(++done, units.size());
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const std::size_t poolSize =
      std::min<std::size_t>(static_cast<std::size_t>(threads > 1 ? threads : 1), units.size());
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < poolSize; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  for (std::size_t r = 0; r < results.size(); ++r) {
    for (std::size_t c = 0; c < entries[r].size(); ++c) {
      for (std::size_t q = 0; q < entries[r][c].size(); ++q) {
        results[r].cases.push_back(std::move(entries[r][c][q]));
        results[r].caseOf.push_back(c);
        results[r].referenceOf.push_back(q);
      }
    }
    if (timings[r].empty()) continue;
    results[r].started = timings[r].front().started;
    results[r].finished = timings[r].front().finished;
    for (const Timing& t : timings[r]) {
      results[r].computeSeconds += t.seconds;
      results[r].started = std::min(results[r].started, t.started);
      results[r].finished = std::max(results[r].finished, t.finished);
    }
  }
  return results;
}

}  // namespace koopinv::app
