// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/study.h"

#include "core/model_inverse.h"
#include "core/number_text.h"
#include "core/random_stream.h"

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
  const std::vector<TestReference> tests = testReferences(spec);
  for (std::size_t q = 0; q < tests.size(); ++q) {
    const Eigen::Index a = windowIndex(tests[q].windowBegin, step, true);
    const Eigen::Index b = windowIndex(tests[q].windowEnd, step, false);
    if (a > b) {
      const std::string field = spec.tracking.references.empty()
                                    ? "tracking.window"
                                    : "tracking.references[" + std::to_string(q) + "].window";
      problems.push_back(field + ": expected at least one grid point inside [" +
                         numberText(tests[q].windowBegin) + ", " + numberText(tests[q].windowEnd) +
                         "], got none");
    }
  }
  const IdentificationSpec& id = spec.identification;
  const Eigen::Index firstStep = wholeSteps(s.first, step), dtSteps = wholeSteps(spec.op.dt, step);
  if (spec.method == Method::koopman && id.design == Design::shifted && s.count > 0 && firstStep >= 0 && dtSteps >= 1) {
    // The long experiment is read at t_j - d dt for d up to N (and, with finite differences,
    // (r + 1) / 2 steps either side of t_j): the earliest reading must lie past the start
    // transient, or the shifted readings are not shifted responses. Compared in whole steps.
    const Eigen::Index back = std::max<Eigen::Index>(
        spec.op.N * dtSteps, id.derivatives == DerivativeSource::finite_difference ? (spec.relativeDegree + 1) / 2 : 0);
    const double settleSteps = id.settle / step;
    const Eigen::Index settleStep = static_cast<Eigen::Index>(std::ceil(settleSteps - 1e-9 * std::max(1.0, settleSteps)));
    if (firstStep - back < settleStep) {
      const double earliest = static_cast<double>(firstStep - back) * step;
      const double needed = static_cast<double>(settleStep + back) * step;
      problems.push_back("identification.samples.first: the shifted design reads the long experiment from t = " +
                         numberText(earliest) + " (t_1 - " +
                         (back == spec.op.N * dtSteps ? std::string("N dt") : std::string("the finite differences' reach")) +
                         "), inside the start transient (identification.settle = " + numberText(id.settle) +
                         "); expected t_1 >= " + numberText(needed) + ", got " + numberText(s.first));
    }
  }
  return problems;
}

ExperimentPlan experimentPlan(const CaseSpec& spec) {
  ExperimentPlan plan;
  plan.shape = OperatorShape{spec.op.N, spec.op.dt, spec.relativeDegree};
  plan.step = spec.simulation.step;
  plan.dtSteps = wholeSteps(spec.op.dt, plan.step);
  plan.sampleSteps = sampleSteps(spec);
  plan.repetitions = spec.identification.repetitions;
  plan.disturbance = spec.identification.disturbance;
  plan.hold = spec.simulation.identifyWith;
  plan.design = spec.identification.design;
  plan.derivatives = spec.identification.derivatives;
  return plan;
}

const char* statusName(CaseStatus status) {
  switch (status) {
    case CaseStatus::ok: return "ok";
    case CaseStatus::diverged: return "diverged";
    case CaseStatus::identified: return "identified";
  }
  return "unknown";
}

const char* methodName(Method method) {
  switch (method) {
    case Method::koopman: return "koopman";
    case Method::stable_inverse: return "stable-inverse";
    case Method::causal_inverse: return "causal-inverse";
  }
  return "unknown";
}

const Reference& trainingReference(const CaseSpec& spec) {
  return spec.identification.reference ? *spec.identification.reference : spec.reference;
}

std::vector<TestReference> testReferences(const CaseSpec& spec) {
  if (!spec.tracking.references.empty()) return spec.tracking.references;
  return {TestReference{std::string(), spec.reference, spec.tracking.windowBegin, spec.tracking.windowEnd}};
}

std::string entryLabel(const CaseSpec& spec, const TestReference& test) {
  return test.label.empty() ? spec.label : spec.label + " / " + test.label;
}

CaseSpec entrySpec(const CaseSpec& spec, std::size_t q) {
  const std::vector<TestReference> tests = testReferences(spec);
  if (q >= tests.size()) throw std::invalid_argument("entrySpec: no such test reference");
  CaseSpec entry = spec;
  entry.identification.reference = trainingReference(spec);
  entry.reference = tests[q].reference;
  entry.tracking.windowBegin = tests[q].windowBegin;
  entry.tracking.windowEnd = tests[q].windowEnd;
  entry.tracking.references.clear();
  entry.label = entryLabel(spec, tests[q]);
  return entry;
}

OperatorFit identifyOperator(const CaseSpec& spec, const ExperimentPlan& plan, const Eigen::Ref<const Eigen::MatrixXd>& O) {
  const Eigen::RowVectorXd Od = desiredOutputs(trainingReference(spec), plan);  // Eq. (27)
  const IdentificationSpec& id = spec.identification;
  return id.regularisation.ridge ? ridgeFit(O, Od, id.rankThreshold, id.regularisation)  // Eq. (28) with a ridge term
                                 : fitOperator(O, Od, id.rankThreshold);                 // Eq. (29)
}

std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, WorkPool* pool) {
  CaseOptions options;
  options.pool = pool;
  return runCase(spec, seed, options);
}

std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, const CaseOptions& options) {
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const double step = spec.simulation.step;
  const ExperimentPlan plan = experimentPlan(spec);
  const OperatorShape& shape = plan.shape;
  const Eigen::Index horizonSteps = wholeSteps(spec.tracking.horizon, step);

  // The step-invariant matrices, once per (plant, step, hold) of the case.
  const Discretisation trackWith = discretise(spec.plant, step, spec.simulation.trackWith);
  OperatorFit fit;
  int experiments = 0;
  if (spec.method == Method::koopman) {
    // The experiments' inputs are the method's only knowledge besides the measured outputs.
    const Reference& training = trainingReference(spec);
    const Discretisation identifyWith = spec.simulation.identifyWith == spec.simulation.trackWith
                                            ? trackWith
                                            : discretise(spec.plant, step, spec.simulation.identifyWith);
    ExperimentSchedule schedule;
    schedule.pool = options.pool;
    schedule.blockRows = options.blockRows;
    fit = identifyOperator(spec, plan, simulatedOutputs(spec.plant, identifyWith, training, plan, seed, schedule));
    experiments = plan.repetitions * plan.experiments();
  }

  const std::vector<TestReference> tests = testReferences(spec);
  std::vector<CaseResult> entries(tests.size());
  // Each test reference is tracked alone, from its own stream: in parallel, in any order.
  forEach(options.pool, tests.size(), [&](std::size_t q) {
    const TestReference& test = tests[q];
    CaseResult& result = entries[q];
    result.label = entryLabel(spec, test);
    result.caseLabel = spec.label;
    result.reference = test.label;
    result.method = spec.method;
    result.design = spec.identification.design;
    result.fit = fit;
    result.experiments = experiments;

    TrackingPlan tracking;
    tracking.step = step;
    tracking.horizonSteps = horizonSteps;
    tracking.dtSteps = plan.dtSteps;
    tracking.windowBegin = windowIndex(test.windowBegin, step, true);
    tracking.windowEnd = std::min(windowIndex(test.windowEnd, step, false), horizonSteps);
    tracking.sampleSteps = plan.sampleSteps;
    tracking.disturbance = spec.tracking.disturbance;
    tracking.divergenceBound = spec.tracking.divergenceBound;
    tracking.hold = spec.simulation.trackWith;
    const std::uint64_t stream = streamKey(seed, Phase::tracking, 0, static_cast<std::uint64_t>(q));
    switch (spec.method) {
      case Method::koopman:
        // Eq. (9), Phi formed a chunk of grid points at a time: the numbers of trackReference
        // with the whole basis.
        result.tracking = trackInput(spec.plant, trackWith, test.reference,
                                     operatorInputOnGrid(fit.K, test.reference, shape, step, plan.dtSteps,
                                                         horizonSteps, options.inputChunk),
                                     tracking, stream);
        break;
      case Method::stable_inverse:
        result.tracking = trackInput(spec.plant, trackWith, test.reference,
                                     stableInverseInput(spec.plant, spec.relativeDegree, test.reference, step, horizonSteps),
                                     tracking, stream);
        break;
      case Method::causal_inverse:
        result.tracking = trackInput(spec.plant, trackWith, test.reference,
                                     causalInverseInput(spec.plant, spec.relativeDegree, test.reference, step, horizonSteps),
                                     tracking, stream);
        break;
    }
    result.status = result.tracking.diverged ? CaseStatus::diverged : CaseStatus::ok;
  });
  return entries;
}

}  // namespace koopinv
