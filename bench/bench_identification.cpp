// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmarks of the paper's study, as the built-in study files define it: the 42 basis
// experiments (10,001 steps each, batched as the columns of one state matrix), and the whole
// `paper` study (5 cases, 756 experiments) on one core.
// Run: make bench   (or build/bin/koopinv-bench --benchmark_repetitions=5)
#include <benchmark/benchmark.h>

#include <vector>

#include "app/builtin_studies.h"
#include "app/study_file.h"
#include "core/study.h"

namespace {

using namespace koopinv;

/// The 42 basis experiments of one repetition of the study's first case, with the basis
/// functions computed beforehand.
void basisExperiments(benchmark::State& state, const char* study) {
  const CaseSpec spec = app::loadStudy(QString::fromLatin1(study)).study.cases.front();
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.method);
  const Eigen::MatrixXd basis =
      basisOnGrid(spec.reference, plan.shape, plan.step, plan.dtSteps, plan.sampleSteps.back());
  for (auto _ : state) {
    const Eigen::MatrixXd O = measureOutputs(spec.plant, disc, basis, plan, 1, 0);
    benchmark::DoNotOptimize(O.data());
  }
  state.counters["experiment_steps"] = benchmark::Counter(
      static_cast<double>(basis.rows() * (plan.sampleSteps.back() + 1)),
      benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(basisExperiments, paper_nominal, "paper-nominal")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(basisExperiments, paper_disturbed, "paper-disturbed")->Unit(benchmark::kMillisecond);

/// `koopinv run paper --threads 1` without the printing: every case of the three studies.
void paperStudy(benchmark::State& state) {
  std::vector<CaseSpec> cases;
  for (const QString& name : app::expandStudyName(QStringLiteral("paper"))) {
    const app::LoadedStudy loaded = app::loadStudy(name);
    cases.insert(cases.end(), loaded.study.cases.begin(), loaded.study.cases.end());
  }
  for (auto _ : state)
    for (const CaseSpec& c : cases) benchmark::DoNotOptimize(runCase(c, 1).front().fit.K.data());
}
BENCHMARK(paperStudy)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
