// SPDX-License-Identifier: GPL-3.0-or-later
// A nest against its cases computed one by one: noise-sweep's 20% level for one seed, the seven
// cases M = 1, 2, 5, 10, 20, 50, 100 (assets/studies/noise-sweep.json). Separately they simulate
// 1 + 2 + 5 + 10 + 20 + 50 + 100 = 188 repetitions of 42 experiments of 10,001 steps; as one nest
// (runNest) the 100 repetitions of M = 100 once. Every iteration checks each member's K against
// the bytes of the case computed alone.
// Run: build/bin/koopinv-bench --benchmark_filter=noiseSweepLevel --benchmark_repetitions=5
//        --benchmark_enable_random_interleaving=true   (one line)
#include <benchmark/benchmark.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace {

using namespace koopinv;

constexpr std::uint64_t kSeed = 1;

/// noise-sweep's cases, and the indices of its 20% level's nest.
struct Level {
  std::vector<CaseSpec> cases;
  std::vector<std::size_t> nest;
  std::vector<Eigen::VectorXd> K;  ///< of each member computed alone on one thread
};

const Level& level() {
  static const Level l = [] {
    Level out;
    out.cases = app::loadStudy(QStringLiteral("noise-sweep")).study.cases;
    for (std::size_t c = 0; c < out.cases.size(); ++c)
      if (out.cases[c].label.rfind("20% ", 0) == 0) out.nest.push_back(c);
    if (out.nest.size() != 7 || caseNests(out.cases, out.nest).size() != 1)
      throw std::runtime_error("noise-sweep: expected the 20% level to be one nest of 7 cases");
    for (const std::size_t c : out.nest) out.K.push_back(runCase(out.cases[c], kSeed).front().fit.K);
    return out;
  }();
  return l;
}

bool sameBytes(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// state.range(0): threads; state.range(1): 1 for the nest, 0 for the cases one by one.
void noiseSweepLevel(benchmark::State& state) {
  const Level& l = level();
  WorkPool pool(static_cast<int>(state.range(0)));
  const bool nested = state.range(1) == 1;
  for (auto _ : state) {
    std::vector<Eigen::VectorXd> K;
    if (nested) {
      for (const std::vector<CaseResult>& entries : runNest(l.cases, l.nest, kSeed, CaseOptions{&pool}))
        K.push_back(entries.front().fit.K);
    } else {
      for (const std::size_t c : l.nest) K.push_back(runCase(l.cases[c], kSeed, &pool).front().fit.K);
    }
    for (std::size_t k = 0; k < K.size(); ++k) {
      if (!sameBytes(K[k], l.K[k])) {
        state.SkipWithError("a member's K differs from the case computed alone");
        return;
      }
    }
  }
  state.SetLabel(nested ? "nest" : "separate");
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["repetitions"] = nested ? 100.0 : 188.0;
}
BENCHMARK(noiseSweepLevel)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "nested"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
