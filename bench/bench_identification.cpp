// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmarks of the paper's study, as the built-in study files define it: the 42 basis
// experiments (10,001 steps each, batched as the columns of one state matrix), and the whole
// `paper` study (5 cases, 756 experiments) on one core; beyond the paper, one case of the
// `generalization` study per design (42 experiments of 25,001 steps against 3 of 26,001) and the
// ridge fits with lambda chosen by GCV and by hold-out.
// Run: make bench   (or build/bin/koopinv-bench --benchmark_repetitions=5)
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <vector>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "core/study.h"

namespace {

using namespace koopinv;

/// The 42 basis experiments of one repetition of the study's first case, with the basis
/// functions computed beforehand.
void basisExperiments(benchmark::State& state, const char* study) {
  const CaseSpec spec = app::loadStudy(QString::fromLatin1(study)).study.cases.front();
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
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

const CaseSpec& generalizationCase(const char* label) {
  static const app::LoadedStudy loaded = app::loadStudy(QStringLiteral("generalization"));
  for (const CaseSpec& c : loaded.study.cases)
    if (c.label == label) return c;
  throw std::runtime_error("no case");
}

/// Identification (the experiments and the fit) and tracking of three references, per design.
void generalizationCaseBench(benchmark::State& state, const char* label) {
  const CaseSpec& spec = generalizationCase(label);
  for (auto _ : state) benchmark::DoNotOptimize(runCase(spec, 1).front().fit.K.data());
}
BENCHMARK_CAPTURE(generalizationCaseBench, per_basis, "multisine per-basis")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(generalizationCaseBench, shifted, "multisine shifted")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(generalizationCaseBench, ridge_gcv, "ridge gcv 5% noise")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(generalizationCaseBench, ridge_holdout, "ridge holdout 5% noise")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(generalizationCaseBench, stable_inverse, "stable inverse")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
