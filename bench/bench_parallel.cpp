// SPDX-License-Identifier: GPL-3.0-or-later
// The speed-up of one case on a pool of threads: the paper's Monte Carlo case (Section V.C, 20%
// disturbances) with M = 100 repetitions, 4,200 experiments of 10,001 steps, computed by runCase
// with a pool of 1 and of 2 threads. Every iteration checks that K is the bytes of the 1-thread K.
// Run: build/bin/koopinv-bench --benchmark_filter=monteCarlo100 --benchmark_repetitions=5
//        --benchmark_enable_random_interleaving=true   (one line)
#include <benchmark/benchmark.h>

#include <cstring>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace {

using namespace koopinv;

/// paper-monte-carlo's last case with M = 100.
const CaseSpec& monteCarloCase() {
  static const CaseSpec spec = [] {
    CaseSpec c = app::loadStudy(QStringLiteral("paper-monte-carlo")).study.cases.back();
    c.identification.repetitions = 100;
    return c;
  }();
  return spec;
}

const Eigen::VectorXd& sequentialK() {
  static const Eigen::VectorXd K = runCase(monteCarloCase(), 1).front().fit.K;
  return K;
}

void monteCarlo100(benchmark::State& state) {
  const CaseSpec& spec = monteCarloCase();
  const Eigen::VectorXd& expected = sequentialK();
  WorkPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<CaseResult> entries = runCase(spec, 1, &pool);
    const Eigen::VectorXd& K = entries.front().fit.K;
    if (K.size() != expected.size() ||
        std::memcmp(K.data(), expected.data(), sizeof(double) * static_cast<std::size_t>(K.size())) != 0) {
      state.SkipWithError("K differs from the 1-thread K");
      break;
    }
  }
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["experiment_steps"] =
      benchmark::Counter(100.0 * 42.0 * 10001.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(monteCarlo100)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
