// SPDX-License-Identifier: GPL-3.0-or-later
// One case computed (study.h): the grid relations a case must satisfy and the fields their
// messages name, the experiment plan of a case, its training and test references and the labels
// and specs of its entries, and runCase: one entry per test reference, replayed bit for bit,
// diverged as an outcome, off-grid cases refused.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/number_text.h"
#include "core/reference.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using testing::sameBits;

/// Whether two references give the same y_d: the same kind and the same values at a few times
/// spread over the paper's horizon, bit for bit (the same function of the same numbers).
::testing::AssertionResult sameReference(const Reference& a, const Reference& b) {
  if (a.kind != b.kind) return ::testing::AssertionFailure() << "kinds differ";
  for (const double t : {0.0, 7.25, 33.3, 50.5, 81.125, 100.0})
    if (!(referenceValue(a, t, 0) == referenceValue(b, t, 0)))
      return ::testing::AssertionFailure() << "y_d(" << t << "): " << referenceValue(a, t, 0) << " vs " << referenceValue(b, t, 0);
  return ::testing::AssertionSuccess();
}

/// The paper's case tested on two references of its own, each with its window.
CaseSpec caseWithTestReferences() {
  CaseSpec spec = testing::paperCase();
  spec.tracking.references = {TestReference{"slow sine", Reference::sine(0.5, 0.05, 0.3), 60.0, 95.0},
                              TestReference{"fast sine", Reference::sine(1.0, 0.2, 0.0), 55.0, 100.0}};
  return spec;
}

TEST(Identification, RunCaseReplaysBitForBitAndDependsOnSeed) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.tracking.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.identification.repetitions = 2;
  const CaseResult a = runCase(spec, 3).front();
  const CaseResult b = runCase(spec, 3).front();
  const CaseResult c = runCase(spec, 4).front();
  EXPECT_EQ(a.experiments, 84);
  EXPECT_TRUE(testing::sameBits(a.fit.K, b.fit.K));
  EXPECT_TRUE(testing::sameBits(a.fit.singularValues, b.fit.singularValues));
  EXPECT_TRUE(testing::sameBits(a.tracking.y, b.tracking.y));
  EXPECT_TRUE(testing::sameBits(a.tracking.u, b.tracking.u));
  ASSERT_TRUE(a.tracking.metrics && b.tracking.metrics);
  EXPECT_EQ(a.tracking.metrics->maxAbsError, b.tracking.metrics->maxAbsError);
  // Another seed: other disturbances, so another K and another measured output.
  EXPECT_GT((a.fit.K - c.fit.K).norm(), 1e-6);
  EXPECT_GT((a.tracking.y - c.tracking.y).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Identification, RunCaseRejectsOffGridCases) {
  CaseSpec spec = testing::paperCase();
  spec.op.dt = 0.505;
  EXPECT_FALSE(gridProblems(spec).empty());
  EXPECT_THROW(runCase(spec, 1), std::invalid_argument);
  EXPECT_TRUE(gridProblems(testing::paperCase()).empty());
}

TEST(Tracking, DivergedCaseIsAnOutcomeOfRunCase) {
  CaseSpec spec = testing::paperCase();
  spec.tracking.divergenceBound = 0.1;  // |u| ~ 0.5 > 0.1 max|y_d|: stops at once
  const CaseResult result = runCase(spec, 1).front();
  EXPECT_EQ(result.status, CaseStatus::diverged);
  EXPECT_TRUE(result.tracking.diverged);
  EXPECT_FALSE(result.tracking.metrics.has_value());
  EXPECT_GE(result.tracking.divergedAt, 0.0);
  EXPECT_LT(result.tracking.divergedAt, 100.0);
}

TEST(Study, TrainingAndTestReferencesDefaultToTheCasesReference) {
  CaseSpec spec = testing::paperCase();
  // Without identification.reference the case trains on its reference; with one, on that.
  EXPECT_EQ(&trainingReference(spec), &spec.reference);
  spec.identification.reference = Reference::multisine({{1.0, 0.1, 0.0}, {0.3, 0.7, 1.0}});
  EXPECT_EQ(&trainingReference(spec), &*spec.identification.reference);

  // Without test references: one unlabelled entry, the case's reference on the tracking window,
  // labelled by the case alone.
  const std::vector<TestReference> defaults = testReferences(spec);
  ASSERT_EQ(defaults.size(), 1u);
  EXPECT_EQ(defaults[0].label, "");
  EXPECT_TRUE(sameReference(defaults[0].reference, spec.reference));
  EXPECT_EQ(defaults[0].windowBegin, 50.5);
  EXPECT_EQ(defaults[0].windowEnd, 100.0);
  EXPECT_EQ(entryLabel(spec, defaults[0]), "paper");
  const CaseSpec alone = entrySpec(spec, 0);
  EXPECT_EQ(alone.label, "paper");
  EXPECT_TRUE(sameReference(alone.reference, spec.reference));
  EXPECT_THROW(entrySpec(spec, 1), std::invalid_argument);
}

TEST(Study, EntriesAreLabelledCaseSlashReferenceAndSeeTheirReferencesWindow) {
  CaseSpec spec = caseWithTestReferences();
  spec.identification.reference = Reference::multisine({{1.0, 0.1, 0.0}, {0.3, 0.7, 1.0}});
  const std::vector<TestReference> tests = testReferences(spec);
  ASSERT_EQ(tests.size(), 2u);  // tracking.references, in order
  EXPECT_EQ(tests[0].label, "slow sine");
  EXPECT_EQ(tests[1].label, "fast sine");
  EXPECT_EQ(entryLabel(spec, tests[0]), "paper / slow sine");
  EXPECT_EQ(entryLabel(spec, tests[1]), "paper / fast sine");

  for (std::size_t q = 0; q < tests.size(); ++q) {
    SCOPED_TRACE(tests[q].label);
    const CaseSpec entry = entrySpec(spec, q);
    EXPECT_EQ(entry.label, "paper / " + tests[q].label);
    // The test reference becomes the case's reference and window; no other test reference is
    // left, and the entry still trains on the case's training reference.
    EXPECT_TRUE(sameReference(entry.reference, spec.tracking.references[q].reference));
    EXPECT_EQ(entry.tracking.windowBegin, spec.tracking.references[q].windowBegin);
    EXPECT_EQ(entry.tracking.windowEnd, spec.tracking.references[q].windowEnd);
    EXPECT_TRUE(entry.tracking.references.empty());
    ASSERT_TRUE(entry.identification.reference.has_value());
    EXPECT_TRUE(sameReference(*entry.identification.reference, trainingReference(spec)));
    // Seen alone, the entry is one unlabelled test of its own reference, labelled as the entry.
    const std::vector<TestReference> own = testReferences(entry);
    ASSERT_EQ(own.size(), 1u);
    EXPECT_EQ(entryLabel(entry, own[0]), entry.label);
    EXPECT_EQ(own[0].windowBegin, tests[q].windowBegin);
    EXPECT_EQ(own[0].windowEnd, tests[q].windowEnd);
    // Nothing else of the case changes.
    EXPECT_EQ(entry.op.N, spec.op.N);
    EXPECT_EQ(entry.op.dt, spec.op.dt);
    EXPECT_EQ(entry.simulation.step, spec.simulation.step);
    EXPECT_EQ(entry.identification.samples.first, spec.identification.samples.first);
    EXPECT_EQ(entry.identification.samples.count, spec.identification.samples.count);
    EXPECT_EQ(entry.tracking.horizon, spec.tracking.horizon);
  }
  EXPECT_THROW(entrySpec(spec, 2), std::invalid_argument);
}

TEST(Study, EachEntryOfRunCaseIsItsEntrySpecRunAlone) {
  // runCase gives one entry per test reference, in order, labelled "<case> / <reference>"; entry
  // q is what runCase computes for entrySpec(case, q) alone: the same K (trained on the case's
  // reference, not on the test reference) and the same tracking, bit for bit. Noise-free, so
  // the tracking stream of entry q (seed, tracking, 0, q) draws nothing.
  const CaseSpec spec = caseWithTestReferences();
  const std::vector<CaseResult> entries = runCase(spec, 1);
  ASSERT_EQ(entries.size(), 2u);
  for (std::size_t q = 0; q < entries.size(); ++q) {
    const CaseResult& e = entries[q];
    const TestReference& test = spec.tracking.references[q];
    SCOPED_TRACE(test.label);
    EXPECT_EQ(e.label, "paper / " + test.label);
    EXPECT_EQ(e.caseLabel, "paper");
    EXPECT_EQ(e.reference, test.label);
    // The entry tracks its own reference: y_d is test reference q on the grid (bit for bit, the
    // same function at the same grid times k step).
    ASSERT_EQ(e.tracking.yd.size(), 10001);
    for (Eigen::Index k = 0; k < e.tracking.yd.size(); k += 50)
      ASSERT_EQ(e.tracking.yd(k), referenceValue(test.reference, static_cast<double>(k) * 0.01, 0)) << "k " << k;

    const std::vector<CaseResult> alone = runCase(entrySpec(spec, q), 1);
    ASSERT_EQ(alone.size(), 1u);
    EXPECT_EQ(alone[0].label, e.label);
    EXPECT_TRUE(sameBits(alone[0].fit.K, e.fit.K));
    EXPECT_TRUE(sameBits(alone[0].fit.K, entries[0].fit.K));  // one K per case
    EXPECT_TRUE(sameBits(alone[0].tracking.u, e.tracking.u));
    EXPECT_TRUE(sameBits(alone[0].tracking.y, e.tracking.y));
    ASSERT_TRUE(alone[0].tracking.metrics && e.tracking.metrics);
    EXPECT_EQ(alone[0].tracking.metrics->maxAbsError, e.tracking.metrics->maxAbsError);  // the same window
  }
  // The two references are tracked differently (the check above is not of one entry twice).
  EXPECT_GT((entries[0].tracking.u - entries[1].tracking.u).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Study, ExperimentPlanIsTheCasesOperatorGridSamplesAndDesign) {
  CaseSpec spec = testing::paperCase();
  spec.simulation = SimulationSpec{0.01, Hold::zoh, Hold::foh};  // identified with zoh, tracked with foh
  spec.identification.repetitions = 7;
  spec.identification.disturbance = Disturbance{0.1, 0.2, 0.05};
  spec.tracking.disturbance = Disturbance{0.3, 0.4, 0.02};  // not the identification's
  spec.identification.design = Design::shifted;
  spec.identification.derivatives = DerivativeSource::finite_difference;
  const ExperimentPlan plan = experimentPlan(spec);
  EXPECT_EQ(plan.shape.N, 20);
  EXPECT_EQ(plan.shape.dt, 0.5);
  EXPECT_EQ(plan.shape.r, 2);
  EXPECT_EQ(plan.step, 0.01);
  EXPECT_EQ(plan.dtSteps, 50);
  ASSERT_EQ(plan.sampleSteps.size(), 100u);
  for (std::size_t j = 0; j < plan.sampleSteps.size(); ++j)  // t_j = 50.5 + 0.5 (j - 1)
    EXPECT_EQ(plan.sampleSteps[j], 5050 + 50 * static_cast<Eigen::Index>(j)) << "j " << j;
  EXPECT_EQ(plan.repetitions, 7);
  EXPECT_EQ(plan.disturbance.w, 0.1);
  EXPECT_EQ(plan.disturbance.h, 0.2);
  EXPECT_EQ(plan.disturbance.hold, 0.05);
  EXPECT_EQ(plan.hold, Hold::zoh);
  EXPECT_EQ(plan.design, Design::shifted);
  EXPECT_EQ(plan.derivatives, DerivativeSource::finite_difference);
}

TEST(Study, GridProblemsNameTheFieldOfEachOffGridQuantity) {
  // One message per broken relation, each naming the study-file field, the value and what was
  // expected (docs/study-files.md, "Errors"); the paper's case has none.
  EXPECT_EQ(gridProblems(testing::paperCase()), std::vector<std::string>{});
  const std::string grid = ": expected a whole multiple of simulation.step (0.01), got ";
  const auto problemsOf = [](auto edit) {
    CaseSpec spec = testing::paperCase();
    edit(spec);
    return gridProblems(spec);
  };
  using Problems = std::vector<std::string>;

  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.simulation.step = 0.0; }),
            Problems{"simulation.step: expected a positive number, got 0"});
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.op.dt = 0.505; }), Problems{"operator.dt" + grid + "0.505"});
  // An off-grid first puts every sample time off the grid: the first one is named too.
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.identification.samples.first = 50.125; }),
            (Problems{"identification.samples.first" + grid + "50.125",
                      "identification.samples: expected every sample time first + (j - 1) step on the grid of "
                      "simulation.step (0.01), got t_1 = 50.125"}));
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.identification.samples.step = 0.505; }),
            (Problems{"identification.samples.step" + grid + "0.505",
                      "identification.samples: expected every sample time first + (j - 1) step on the grid of "
                      "simulation.step (0.01), got t_2 = " + numberText(50.5 + 0.505)}));
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.tracking.horizon = 100.005; }), Problems{"tracking.horizon" + grid + "100.005"});
  // The hold of an active disturbance, in identification or tracking; an inactive one is not read.
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.identification.disturbance = Disturbance{0.1, 0.0, 0.015625}; }),
            Problems{"identification.disturbance.hold" + grid + "0.015625"});
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.tracking.disturbance = Disturbance{0.0, 0.1, 0.015625}; }),
            Problems{"tracking.disturbance.hold" + grid + "0.015625"});
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.tracking.disturbance = Disturbance{0.0, 0.0, 0.015625}; }), Problems{});
  // A window between two grid points: the case's, or test reference q's.
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.tracking.windowBegin = 50.50390625, c.tracking.windowEnd = 50.5078125; }),
            Problems{"tracking.window: expected at least one grid point inside [50.50390625, 50.5078125], got none"});
  EXPECT_EQ(problemsOf([](CaseSpec& c) {
              c.tracking.references = {TestReference{"a", c.reference, 50.5, 100.0}, TestReference{"b", c.reference, 60.001, 60.009}};
            }),
            Problems{"tracking.references[1].window: expected at least one grid point inside [60.001, 60.009], got none"});
  // The shifted design reads the long experiment from t_1 - N dt = 50.5 - 20 * 0.5 = 40.5: the
  // start transient must end by then.
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.identification.design = Design::shifted, c.identification.settle = 40.5; }), Problems{});
  EXPECT_EQ(problemsOf([](CaseSpec& c) { c.identification.design = Design::shifted, c.identification.settle = 45.0; }),
            Problems{"identification.samples.first: the shifted design reads the long experiment from t = 40.5 (t_1 - N dt), "
                     "inside the start transient (identification.settle = 45); expected t_1 >= 55, got 50.5"});
}

TEST(Study, IdentifyOperatorIsTheFitRunCaseMakes) {
  // identifyOperator on the case's averaged outputs gives the K of runCase, bit for bit, for
  // the plain fit and for the ridge fit: koopinv run and koopinv identify share it.
  for (const bool ridge : {false, true}) {
    CaseSpec spec = testing::paperCase();
    spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
    spec.identification.repetitions = 2;
    spec.identification.regularisation.ridge = ridge;
    spec.identification.regularisation.choice = LambdaChoice::gcv;
    const ExperimentPlan plan = experimentPlan(spec);
    const Eigen::MatrixXd inputs = experimentInputs(trainingReference(spec), plan);
    const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
    const OperatorFit fit = identifyOperator(spec, plan, averagedOutputs(spec.plant, disc, inputs, plan, 5));
    const std::vector<CaseResult> entries = runCase(spec, 5);
    ASSERT_EQ(entries.size(), 1u);
    EXPECT_TRUE(sameBits(fit.K, entries[0].fit.K)) << (ridge ? "ridge" : "plain");
    EXPECT_EQ(fit.rank, entries[0].fit.rank);
    EXPECT_EQ(fit.lambda, entries[0].fit.lambda);
    EXPECT_EQ(ridge, fit.lambda > 0.0);
    EXPECT_EQ(ridge, !fit.path.lambda.empty());
  }
}

}  // namespace
}  // namespace koopinv
