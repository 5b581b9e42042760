// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/study.h"

#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace koopinv {
namespace {

std::string notOnGrid(const std::string& field, double value, double step) {
  return field + ": expected a whole multiple of simulation.step (" + numberText(step) + "), got " +
         numberText(value);
}

Eigen::Index windowIndex(double time, double step, bool roundUp) {
  const double q = time / step;
  const double tolerance = 1e-9 * std::max(1.0, std::abs(q));
  return static_cast<Eigen::Index>(roundUp ? std::ceil(q - tolerance) : std::floor(q + tolerance));
}

std::vector<Eigen::Index> sampleSteps(const CaseSpec& spec) {
  std::vector<Eigen::Index> steps;
  for (int j = 0; j < spec.identification.samples.count; ++j)
    steps.push_back(wholeSteps(spec.identification.samples.time(j), spec.simulation.step));
  return steps;
}

}  // namespace

std::vector<std::string> gridProblems(const CaseSpec& spec) {
  std::vector<std::string> problems;
  const double step = spec.simulation.step;
  if (!(step > 0.0)) {
    problems.push_back("simulation.step: expected a positive number, got " + numberText(step));
    return problems;
  }
  if (wholeSteps(spec.op.dt, step) < 1) problems.push_back(notOnGrid("operator.dt", spec.op.dt, step));
  const auto checkHold = [&](const Disturbance& d, const std::string& field) {
    if (d.active() && wholeSteps(d.hold, step) < 1) problems.push_back(notOnGrid(field, d.hold, step));
  };
  checkHold(spec.identification.disturbance, "identification.disturbance.hold");
  checkHold(spec.tracking.disturbance, "tracking.disturbance.hold");
  const SampleSpec& s = spec.identification.samples;
  if (wholeSteps(s.first, step) < 0) problems.push_back(notOnGrid("identification.samples.first", s.first, step));
  if (wholeSteps(s.step, step) < 1) problems.push_back(notOnGrid("identification.samples.step", s.step, step));
  for (int j = 0; j < s.count; ++j) {
    if (wholeSteps(s.time(j), step) < 0) {
      problems.push_back("identification.samples: expected every sample time first + (j - 1) step on the grid of simulation.step (" +
                         numberText(step) + "), got t_" + std::to_string(j + 1) + " = " + numberText(s.time(j)));
      break;
    }
  }
  if (wholeSteps(spec.tracking.horizon, step) < 1)
    problems.push_back(notOnGrid("tracking.horizon", spec.tracking.horizon, step));
  const Eigen::Index a = windowIndex(spec.tracking.window_begin, step, true);
  const Eigen::Index b = windowIndex(spec.tracking.window_end, step, false);
  if (a > b) {
    problems.push_back("tracking.window: expected at least one grid point inside [" +
                       numberText(spec.tracking.window_begin) + ", " + numberText(spec.tracking.window_end) +
                       "], got none");
  }
  return problems;
}

ExperimentPlan experimentPlan(const CaseSpec& spec) {
  ExperimentPlan plan;
  plan.shape = OperatorShape{spec.op.N, spec.op.dt, spec.relative_degree};
  plan.step = spec.simulation.step;
  plan.dtSteps = wholeSteps(spec.op.dt, plan.step);
  plan.sampleSteps = sampleSteps(spec);
  plan.repetitions = spec.identification.repetitions;
  plan.disturbance = spec.identification.disturbance;
  plan.method = spec.simulation.identify_with;
  return plan;
}

CaseResult runCase(const CaseSpec& spec, std::uint64_t seed) {
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const double step = spec.simulation.step;
  const ExperimentPlan experiments = experimentPlan(spec);
  const OperatorShape& shape = experiments.shape;

  CaseResult result;
  result.label = spec.label;
  result.experiments = experiments.repetitions * shape.size();

  // The basis functions are the method's only knowledge: computed once, for the experiments
  // (to the last sample time) and the tracking run (to the horizon).
  const Eigen::Index horizonSteps = wholeSteps(spec.tracking.horizon, step);
  const Eigen::MatrixXd basis = basisOnGrid(spec.reference, shape, step, experiments.dtSteps,
                                            std::max(experiments.sampleSteps.back(), horizonSteps));
  // The step-invariant matrices, once per (plant, step, method) of the case.
  const Discretisation identifyWith = discretise(spec.plant, step, spec.simulation.identify_with);
  const Discretisation trackWith = spec.simulation.track_with == spec.simulation.identify_with
                                       ? identifyWith
                                       : discretise(spec.plant, step, spec.simulation.track_with);
  const Eigen::MatrixXd O = averagedOutputs(spec.plant, identifyWith, basis, experiments, seed);
  Eigen::RowVectorXd Od(static_cast<Eigen::Index>(experiments.sampleSteps.size()));
  for (Eigen::Index j = 0; j < Od.size(); ++j)  // Eq. (27), at the grid times of the samples
    Od(j) = referenceValue(spec.reference, static_cast<double>(experiments.sampleSteps[static_cast<std::size_t>(j)]) * step, 0);
  result.fit = fitOperator(O, Od, spec.identification.rank_threshold);

  TrackingPlan tracking;
  tracking.step = step;
  tracking.horizonSteps = horizonSteps;
  tracking.dtSteps = experiments.dtSteps;
  tracking.windowBegin = windowIndex(spec.tracking.window_begin, step, true);
  tracking.windowEnd = std::min(windowIndex(spec.tracking.window_end, step, false), tracking.horizonSteps);
  tracking.sampleSteps = experiments.sampleSteps;
  tracking.disturbance = spec.tracking.disturbance;
  tracking.divergenceBound = spec.tracking.divergence_bound;
  tracking.method = spec.simulation.track_with;
  result.tracking =
      trackReference(spec.plant, trackWith, spec.reference, basis, result.fit.K, tracking, seed);
  result.status = result.tracking.diverged ? CaseStatus::diverged : CaseStatus::ok;
  return result;
}

}  // namespace koopinv
