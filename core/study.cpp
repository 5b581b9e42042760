// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/study.h"

#include "core/diagnostics.h"
#include "core/model_inverse.h"
#include "core/number_text.h"
#include "core/random_stream.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
#include <utility>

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

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool sameBits(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (!sameBits(a(i, j), b(i, j))) return false;
  return true;
}

bool samePlant(const Plant& a, const Plant& b) {
  return sameBits(a.A, b.A) && sameBits(a.B, b.B) && sameBits(a.C, b.C) && sameBits(a.G, b.G) && sameBits(a.x0, b.x0);
}

/// Every field of the references, whichever kind uses it.
bool sameReference(const Reference& a, const Reference& b) {
  if (a.kind != b.kind || a.components.size() != b.components.size() || a.tones != b.tones ||
      a.smoothness != b.smoothness)
    return false;
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const SineComponent &x = a.components[i], &y = b.components[i];
    if (!sameBits(x.amplitude, y.amplitude) || !sameBits(x.frequency, y.frequency) || !sameBits(x.phase, y.phase))
      return false;
  }
  return sameBits(a.bandMin, b.bandMin) && sameBits(a.bandMax, b.bandMax) && sameBits(a.amplitude, b.amplitude) &&
         sameBits(a.from, b.from) && sameBits(a.to, b.to) && sameBits(a.start, b.start) && sameBits(a.end, b.end);
}

/// A hash of some of the fields sameExperiments compares: cases with the same experiments have
/// the same hash.
std::size_t experimentsHash(const CaseSpec& spec) {
  std::uint64_t h = 0x9E3779B97F4A7C15ULL;
  const auto mixIn = [&h](std::uint64_t v) { h = (h ^ v) * 0x100000001B3ULL + (h >> 29); };
  const auto mixDouble = [&mixIn](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    mixIn(bits);
  };
  const IdentificationSpec& id = spec.identification;
  mixIn(static_cast<std::uint64_t>(spec.op.N));
  mixDouble(spec.op.dt);
  mixIn(static_cast<std::uint64_t>(spec.relativeDegree));
  mixDouble(spec.simulation.step);
  mixIn(static_cast<std::uint64_t>(id.samples.count));
  mixDouble(id.samples.first);
  mixDouble(id.samples.step);
  mixDouble(id.disturbance.w);
  mixDouble(id.disturbance.h);
  mixIn(static_cast<std::uint64_t>(trainingReference(spec).kind));
  for (Eigen::Index i = 0; i < spec.plant.A.size(); ++i) mixDouble(spec.plant.A.data()[i]);
  return static_cast<std::size_t>(h);
}

/// The part of runCase after O: the fit from O (koopman; O is released once K is fitted), then
/// every test reference tracked.
std::vector<CaseResult> finishCase(const CaseSpec& spec, std::uint64_t seed, const CaseOptions& options, Eigen::MatrixXd* O) {
  const double step = spec.simulation.step;
  const ExperimentPlan plan = experimentPlan(spec);
  const OperatorShape& shape = plan.shape;
  const Eigen::Index horizonSteps = wholeSteps(spec.tracking.horizon, step);
  // The step-invariant matrices, once per (plant, step, hold) of the case.
  const Discretisation trackWith = discretise(spec.plant, step, spec.simulation.trackWith);
  OperatorFit fit;
  int experiments = 0;
  IdentificationDiagnosis diagnosis;
  if (spec.method == Method::koopman) {
    fit = identifyOperator(spec, plan, *O);
    diagnosis = diagnoseIdentification(&spec.plant, trainingReference(spec), plan, spec.identification.rankThreshold, *O, fit);
    O->resize(0, 0);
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
      case Method::koopman: {
        // Eq. (9), Phi formed a chunk of grid points at a time: the numbers of trackReference
        // with the whole basis. The test reference is evaluated once, for Phi and for y_d.
        const GridReference values = operatorReference(test.reference, shape, step, plan.dtSteps, horizonSteps);
        result.tracking = trackInput(spec.plant, trackWith, values.values.row(0).segment(-values.lo, horizonSteps + 1),
                                     operatorInputOnGrid(fit.K, values, shape, plan.dtSteps, horizonSteps,
                                                         options.inputChunk),
                                     tracking, stream);
        result.warnings = diagnosis.warnings;
        for (Warning& w : diagnoseEntry(plan, fit, diagnosis, values, tracking.windowBegin, tracking.windowEnd).warnings)
          result.warnings.push_back(std::move(w));
        break;
      }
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
    for (Warning& w : trackingDisturbanceWarnings(spec.plant, spec.tracking.disturbance, result.tracking.yClean))
      result.warnings.push_back(std::move(w));
    result.status = result.tracking.diverged ? CaseStatus::diverged : CaseStatus::ok;
  });
  return entries;
}

/// runNest of the cases `members` (one nest, gridProblems checked).
std::vector<std::vector<CaseResult>> runMembers(const std::vector<const CaseSpec*>& members, std::uint64_t seed,
                                                const CaseOptions& options) {
  for (const CaseSpec* spec : members) {
    const std::vector<std::string> problems = gridProblems(*spec);
    if (!problems.empty()) throw std::invalid_argument(problems.front());
  }
  const CaseSpec& lead = *members.front();
  std::vector<Eigen::MatrixXd> outputs(members.size());
  if (lead.method == Method::koopman) {
    // The experiments' inputs are the method's only knowledge besides the measured outputs.
    const ExperimentPlan plan = experimentPlan(lead);
    const Discretisation identifyWith = discretise(lead.plant, plan.step, plan.hold);
    ExperimentSchedule schedule;
    schedule.pool = options.pool;
    schedule.blockRows = options.blockRows;
    std::vector<int> repetitions;
    for (const CaseSpec* spec : members) repetitions.push_back(spec->identification.repetitions);
    outputs = nestedOutputs(lead.plant, identifyWith, trainingReference(lead), plan, seed, repetitions, schedule);
  }
  std::vector<std::vector<CaseResult>> results(members.size());
  // Each member's fit and tracking depend on its O alone: in parallel, in any order.
  forEach(options.pool, members.size(), [&](std::size_t k) {
    results[k] = finishCase(*members[k], seed, options, lead.method == Method::koopman ? &outputs[k] : nullptr);
  });
  return results;
}

}  // namespace

bool sameExperiments(const CaseSpec& a, const CaseSpec& b) {
  if (a.method != Method::koopman || b.method != Method::koopman) return false;
  const IdentificationSpec &x = a.identification, &y = b.identification;
  return samePlant(a.plant, b.plant) && sameReference(trainingReference(a), trainingReference(b)) &&
         a.op.N == b.op.N && sameBits(a.op.dt, b.op.dt) && a.relativeDegree == b.relativeDegree &&
         sameBits(a.simulation.step, b.simulation.step) && a.simulation.identifyWith == b.simulation.identifyWith &&
         x.design == y.design && x.derivatives == y.derivatives && x.samples.count == y.samples.count &&
         sameBits(x.samples.first, y.samples.first) && sameBits(x.samples.step, y.samples.step) &&
         sameBits(x.disturbance.w, y.disturbance.w) && sameBits(x.disturbance.h, y.disturbance.h) &&
         sameBits(x.disturbance.hold, y.disturbance.hold);
}

std::vector<std::vector<std::size_t>> caseNests(const std::vector<CaseSpec>& cases, const std::vector<std::size_t>& indices) {
  std::vector<std::vector<std::size_t>> nests;
  std::unordered_map<std::size_t, std::vector<std::size_t>> byHash;  // hash -> nests with it
  for (const std::size_t c : indices) {
    if (c >= cases.size()) throw std::invalid_argument("caseNests: a case index lies outside the cases");
    const CaseSpec& spec = cases[c];
    std::vector<std::size_t>* nest = nullptr;
    std::vector<std::size_t>* candidates = nullptr;
    if (spec.method == Method::koopman) {
      candidates = &byHash[experimentsHash(spec)];
      for (const std::size_t n : *candidates)
        if (sameExperiments(cases[nests[n].front()], spec)) {
          nest = &nests[n];
          break;
        }
    }
    if (nest) {
      nest->push_back(c);
      continue;
    }
    if (candidates) candidates->push_back(nests.size());
    nests.push_back({c});
  }
  return nests;
}

std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, WorkPool* pool) {
  CaseOptions options;
  options.pool = pool;
  return runCase(spec, seed, options);
}

std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, const CaseOptions& options) {
  return std::move(runMembers({&spec}, seed, options).front());
}

std::vector<std::vector<CaseResult>> runNest(const std::vector<CaseSpec>& cases, const std::vector<std::size_t>& nest,
                                             std::uint64_t seed, const CaseOptions& options) {
  if (nest.empty()) throw std::invalid_argument("runNest: expected at least one case");
  std::vector<const CaseSpec*> members;
  for (const std::size_t c : nest) {
    if (c >= cases.size()) throw std::invalid_argument("runNest: a case index lies outside the cases");
    members.push_back(&cases[c]);
    if (members.size() > 1 && !sameExperiments(*members.front(), *members.back()))
      throw std::invalid_argument("runNest: cases '" + members.front()->label + "' and '" + members.back()->label +
                                  "' do not share their experiments (sameExperiments)");
  }
  return runMembers(members, seed, options);
}

}  // namespace koopinv
