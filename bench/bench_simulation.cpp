// SPDX-License-Identifier: GPL-3.0-or-later
// The cost of one simulation step (simulateBatch's step loop, simulation.h) per experiment, on
// each instruction set this machine runs: the paper's 42 basis experiments of 10,001 steps as
// one batch (paper-disturbed's plant, inputs and sample times), noise-free and with its 5%
// disturbances, and the single experiment of a tracking run (every step's output checked for
// divergence). The counter per_experiment_step is the CPU time per experiment and step.
// Run: taskset -c 1 build/bin/koopinv-bench --benchmark_filter=simulationStep --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "core/random_stream.h"
#include "core/simulation.h"
#include "core/study.h"

namespace {

using namespace koopinv;

struct Batch {
  CaseSpec spec;
  Discretisation disc;
  Eigen::MatrixXd inputs;
  BatchRequest request;
};

/// paper-disturbed's identification batch (42 experiments) or its tracking run (1), with or
/// without its disturbance.
Batch paperBatch(bool tracking, bool noisy) {
  Batch b;
  b.spec = app::loadStudy(QStringLiteral("paper-disturbed")).study.cases.front();
  const ExperimentPlan plan = experimentPlan(b.spec);
  b.disc = discretise(b.spec.plant, plan.step, plan.hold);
  b.inputs = experimentInputs(b.spec.reference, plan);
  if (tracking) b.inputs = b.inputs.row(0).eval();  // one experiment of the same length
  b.request.inputs = &b.inputs;
  b.request.steps = b.inputs.cols() - 1;
  b.request.recordAt = tracking ? std::vector<Eigen::Index>{} : plan.sampleSteps;
  if (tracking)
    for (Eigen::Index k = 0; k < b.inputs.cols(); ++k) b.request.recordAt.push_back(k);
  if (noisy) b.request.disturbance = b.spec.identification.disturbance;
  for (Eigen::Index e = 0; e < b.inputs.rows(); ++e)
    b.request.streams.push_back(streamKey(1, Phase::identification, 0, static_cast<std::uint64_t>(e)));
  b.request.divergenceBound = tracking ? 1e6 : std::numeric_limits<double>::infinity();
  return b;
}

/// Arguments: instruction set (0 sse2, 1 avx2, 2 avx512), disturbed (0/1), tracking (0/1).
void simulationStep(benchmark::State& state) {
  const InstructionSet set = static_cast<InstructionSet>(state.range(0));
  const std::vector<InstructionSet> supported = supportedInstructionSets();
  if (std::find(supported.begin(), supported.end(), set) == supported.end()) {
    state.SkipWithError("this machine does not run the instruction set");
    for (auto _ : state) {
    }
    return;
  }
  Batch b = paperBatch(state.range(2) != 0, state.range(1) != 0);
  b.request.instructionSet = set;
  for (auto _ : state) {
    const BatchResult r = simulateBatch(b.spec.plant, b.disc, b.request);
    benchmark::DoNotOptimize(r.measured.data());
  }
  const double experimentSteps = static_cast<double>(b.inputs.rows() * (b.request.steps + 1));
  // The rate of experiment steps, inverted: CPU seconds per experiment and step.
  state.counters["per_experiment_step"] =
      benchmark::Counter(experimentSteps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(instructionSetName(set)) + (state.range(1) ? " disturbed" : " noise-free") +
                 (state.range(2) ? ", 1 tracking experiment" : ", 42 experiments"));
}
BENCHMARK(simulationStep)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0}})
    ->ArgsProduct({{0, 1, 2}, {1}, {1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
