// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmarks of the paper's study: the 42 basis experiments (10,001 steps each, batched as the
// columns of one state matrix), and the whole `paper` study (5 cases, 756 experiments).
// Run: make bench   (or build/bin/koopinv-bench --benchmark_repetitions=5)
#include <benchmark/benchmark.h>

#include <vector>

#include "core/study.h"

namespace {

using namespace koopinv;

CaseSpec paperCase() {
  CaseSpec s;
  s.label = "default";
  s.plant.A.resize(4, 4);
  s.plant.A << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -1, -4, -5.5, -3.5;
  s.plant.B = Eigen::Vector4d(0, 0, 0, 1);
  s.plant.C = Eigen::RowVector4d(-2, 1, 1, 0);
  s.plant.G = Eigen::Vector4d(0, 0, 0, 1);
  s.plant.x0 = Eigen::Vector4d::Zero();
  s.relative_degree = 2;
  s.reference = Reference::sine(1, 0.1, 0);
  s.identification.samples = {50.5, 0.5, 100};
  s.tracking.horizon = 100;
  s.tracking.window_begin = 50.5;
  s.tracking.window_end = 100;
  return s;
}

ExperimentPlan paperPlan(double disturbance) {
  ExperimentPlan plan;
  plan.shape = {20, 0.5, 2};
  plan.step = 0.01;
  plan.dtSteps = 50;
  for (int j = 0; j < 100; ++j) plan.sampleSteps.push_back(5050 + 50 * j);
  plan.disturbance = {disturbance, disturbance, 0.01};
  return plan;
}

/// The 42 basis experiments of one repetition, the reference's basis computed beforehand.
void BM_BasisExperiments(benchmark::State& state) {
  const CaseSpec spec = paperCase();
  const ExperimentPlan plan = paperPlan(state.range(0) / 100.0);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.method);
  const Eigen::MatrixXd basis = basisOnGrid(spec.reference, plan.shape, plan.step, plan.dtSteps, 10000);
  for (auto _ : state) {
    Eigen::MatrixXd O = measureOutputs(spec.plant, disc, basis, plan, 1, 0);
    benchmark::DoNotOptimize(O.data());
  }
  state.counters["experiment_steps"] =
      benchmark::Counter(42.0 * 10001.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BasisExperiments)->Arg(0)->Arg(5)->ArgName("disturbance_percent")->Unit(benchmark::kMillisecond);

/// The `paper` study on one core: paper-nominal, paper-disturbed, paper-monte-carlo (M = 1, 5, 10).
void BM_PaperStudy(benchmark::State& state) {
  std::vector<CaseSpec> cases;
  cases.push_back(paperCase());
  CaseSpec disturbed = paperCase();
  disturbed.identification.disturbance = {0.05, 0.05, 0.01};
  disturbed.tracking.disturbance = {0.05, 0.05, 0.01};
  cases.push_back(disturbed);
  for (const int M : {1, 5, 10}) {
    CaseSpec c = paperCase();
    c.identification.disturbance = {0.2, 0.2, 0.01};
    c.identification.repetitions = M;
    cases.push_back(c);
  }
  for (auto _ : state)
    for (const CaseSpec& c : cases) benchmark::DoNotOptimize(runCase(c, 1).fit.K.data());
}
BENCHMARK(BM_PaperStudy)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
