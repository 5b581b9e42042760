// SPDX-License-Identifier: GPL-3.0-or-later
// Beyond the paper, on the built-in studies as `koopinv run` computes them: an operator trained
// on a multisine tracks references it never saw, the shifted design reproduces the per-basis K
// with 1 + r experiments, ridge with a data-chosen lambda beats the plain fit under noise, and
// the model-based baselines bound the method from below (stable inverse) and fail as the
// theory says (causal inverse). The bounds are the product's acceptance numbers; the values
// measured when they were set are in the comments.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/study/study_file.h"
#include "core/reference.h"
#include "core/study.h"

namespace koopinv::app {
namespace {

const CaseSpec& caseOf(const LoadedStudy& loaded, const std::string& label) {
  for (const CaseSpec& c : loaded.study.cases)
    if (c.label == label) return c;
  throw std::runtime_error("no case " + label);
}

/// The entry of `entries` tested on `reference`.
const CaseResult& entryOn(const std::vector<CaseResult>& entries, const std::string& reference) {
  for (const CaseResult& e : entries)
    if (e.reference == reference) return e;
  throw std::runtime_error("no entry on " + reference);
}

double smoothStepError(const std::vector<CaseResult>& entries) {
  const CaseResult& e = entryOn(entries, "smooth step");
  EXPECT_TRUE(e.tracking.metrics.has_value()) << e.label;
  return e.tracking.metrics ? e.tracking.metrics->maxAbsError : INFINITY;
}

class Generalization : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    n20 = new LoadedStudy(loadStudy("generalization"));
    n40 = new LoadedStudy(loadStudy("generalization-n40"));
  }
  static void TearDownTestSuite() {
    delete n20;
    delete n40;
  }
  static LoadedStudy* n20;
  static LoadedStudy* n40;
};
LoadedStudy* Generalization::n20 = nullptr;
LoadedStudy* Generalization::n40 = nullptr;

TEST_F(Generalization, EveryCaseHasOneEntryPerTestReferenceLabelledCaseSlashReference) {
  // Every case of the study, baselines too: runCase gives one entry per test reference of the
  // case, in the case's order, entry q labelled "<case> / <reference q>" and tracking reference
  // q; K and the experiment count are the case's, the same in every entry.
  ASSERT_GE(n20->study.cases.size(), 2u);
  for (const CaseSpec& spec : n20->study.cases) {
    SCOPED_TRACE(spec.label);
    const std::vector<TestReference> tests = testReferences(spec);
    ASSERT_GE(tests.size(), 2u) << "the study tests every case on several references";
    const std::vector<CaseResult> entries = runCase(spec, 1);
    ASSERT_EQ(entries.size(), tests.size());
    for (std::size_t q = 0; q < tests.size(); ++q) {
      const CaseResult& e = entries[q];
      SCOPED_TRACE(tests[q].label);
      ASSERT_FALSE(tests[q].label.empty());
      EXPECT_EQ(e.label, spec.label + " / " + tests[q].label);
      EXPECT_EQ(e.caseLabel, spec.label);
      EXPECT_EQ(e.reference, tests[q].label);
      EXPECT_EQ(e.method, spec.method);
      EXPECT_EQ(e.fit.K, entries[0].fit.K);  // one K per case, repeated in every entry
      EXPECT_EQ(e.experiments, entries[0].experiments);
      // Entry q tracks test reference q: its y_d is that reference on the grid, bit for bit (the
      // same function at the same grid times), up to where a diverged entry stops.
      const Eigen::RowVectorXd& yd = e.tracking.yd;
      ASSERT_GT(yd.size(), 0);
      ASSERT_EQ(e.tracking.t.size(), yd.size());
      Eigen::Index other = -1;  // the first grid point where y_d is not test reference q
      for (Eigen::Index k = 0; k < yd.size() && other < 0; k += 25)
        if (!(yd(k) == referenceValue(tests[q].reference, e.tracking.t(k), 0))) other = k;
      EXPECT_EQ(other, -1) << "y_d differs from the test reference at t = " << e.tracking.t(std::max<Eigen::Index>(other, 0));
    }
  }
  // The study as the acceptance describes it: three test references, and the per-basis case's
  // 2N + r = 42 experiments.
  const CaseSpec& perBasis = caseOf(*n20, "multisine per-basis");
  const std::vector<CaseResult> entries = runCase(perBasis, 1);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].label, "multisine per-basis / smooth step");
  EXPECT_EQ(entries[1].label, "multisine per-basis / fast step");
  EXPECT_EQ(entries[2].label, "multisine per-basis / multisine");
  EXPECT_EQ(entries[0].experiments, 42);
}

TEST_F(Generalization, MultisineTrainedOperatorTracksAnUnseenSmoothStep) {
  // Noise-free, foh. Measured: 1.30e-4 at N = 20 and 1.8e-8 at N = 40; the bounds are the
  // acceptance numbers 3e-4 and 2e-5.
  EXPECT_LE(smoothStepError(runCase(caseOf(*n20, "multisine per-basis"), 1)), 3e-4);
  EXPECT_LE(smoothStepError(runCase(caseOf(*n40, "multisine per-basis"), 1)), 2e-5);
}

TEST_F(Generalization, ThePapersSineTrainedOperatorDoesNotGeneralise) {
  // Rank 2: it knows one frequency. Measured 0.24 on the smooth step, 0.63 on the multisine.
  const std::vector<CaseResult> paper = runCase(caseOf(*n20, "sine-trained (paper)"), 1);
  EXPECT_EQ(paper.front().fit.rank, 2);
  EXPECT_GT(smoothStepError(paper), 0.1);
  EXPECT_GT(entryOn(paper, "multisine").tracking.metrics->maxAbsError, 0.1);
}

TEST_F(Generalization, StableInverseTracksToItsFloorAndCausalInverseDiverges) {
  // Measured 1.6e-6 (the first-order hold of the exact inverse input); acceptance 1e-5.
  const std::vector<CaseResult> stable = runCase(caseOf(*n20, "stable inverse"), 1);
  for (const CaseResult& e : stable) {
    EXPECT_EQ(e.method, Method::stable_inverse);
    EXPECT_EQ(e.status, CaseStatus::ok) << e.label;
    EXPECT_EQ(e.fit.K.size(), 0);
    EXPECT_EQ(e.experiments, 0);
    EXPECT_LT(e.tracking.u.cwiseAbs().maxCoeff(), 10.0) << e.label;  // bounded
  }
  EXPECT_LE(smoothStepError(stable), 1e-5);

  const std::vector<CaseResult> causal = runCase(caseOf(*n20, "causal inverse"), 1);
  for (const CaseResult& e : causal) {
    EXPECT_EQ(e.status, CaseStatus::diverged) << e.label;
    EXPECT_FALSE(e.tracking.metrics.has_value());
    // |u| grows like e^t (the zero at s = 1): over the last 5 s before the divergence the
    // log slope is 1 (measured to 1e-6; 0.05 leaves room for the reference's own variation).
    const Eigen::RowVectorXd& u = e.tracking.u;
    const Eigen::Index last = u.size() - 1, back = 500;  // 5 s at step 0.01
    ASSERT_GT(last, back);
    const double slope = std::log(std::abs(u(last)) / std::abs(u(last - back))) / (back * 0.01);
    EXPECT_NEAR(slope, 1.0, 0.05) << e.label;
  }
}

TEST_F(Generalization, ShiftedDesignReproducesThePerBasisOperatorWithThreeExperiments) {
  const std::vector<CaseResult> perBasis = runCase(caseOf(*n20, "multisine per-basis"), 1);
  const std::vector<CaseResult> shifted = runCase(caseOf(*n20, "multisine shifted"), 1);
  EXPECT_EQ(perBasis.front().experiments, 42);
  EXPECT_EQ(shifted.front().experiments, 3);  // 1 + r
  EXPECT_EQ(shifted.front().design, Design::shifted);
  const Eigen::VectorXd& a = perBasis.front().fit.K;
  const Eigen::VectorXd& b = shifted.front().fit.K;
  // Only the start transients differ, e^(-0.5 * 40) ~ 2e-9 (measured 2.2e-9); acceptance 1e-6.
  EXPECT_LT((b - a).norm() / a.norm(), 1e-6);
  EXPECT_GT((b - a).norm(), 0.0);  // they are two computations, not one
}

TEST_F(Generalization, ShiftedDesignRejectsSamplesInsideTheStartTransient) {
  CaseSpec spec = caseOf(*n20, "multisine shifted");
  spec.identification.settle = 45.0;  // t_1 - N dt = 40.25 < 45
  const std::vector<std::string> problems = gridProblems(spec);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems.front(),
            "identification.samples.first: the shifted design reads the long experiment from t = 40.25 (t_1 - N dt), "
            "inside the start transient (identification.settle = 45); expected t_1 >= 55, got 50.25");
  EXPECT_THROW(runCase(spec, 1), std::invalid_argument);
  // Finite differences reach (r + 1) / 2 steps before t_1: with N dt below that reach, the
  // differences bound the earliest reading (r = 3: 2 steps before t_1 = 0.02, so t = 0).
  spec.op = OperatorSpec{1, 0.01};
  spec.relativeDegree = 3;
  spec.identification.settle = 0.0;
  spec.identification.derivatives = DerivativeSource::finite_difference;
  spec.identification.samples = SampleSpec{0.02, 0.01, 10};
  EXPECT_TRUE(gridProblems(spec).empty());
  spec.identification.settle = 0.005;  // the reading at t = 0 lies inside it
  ASSERT_EQ(gridProblems(spec).size(), 1u);
  EXPECT_EQ(gridProblems(spec).front(),
            "identification.samples.first: the shifted design reads the long experiment from t = 0 (t_1 - the finite "
            "differences' reach), inside the start transient (identification.settle = 0.005); expected t_1 >= 0.03, got 0.02");
}

TEST_F(Generalization, RidgeWithDataChosenLambdaBeatsThePlainFitUnderNoiseOverTenSeeds) {
  // 5% process and measurement noise, M = 1. Mean smooth-step error over seeds 1-10, measured:
  // plain 0.05632, gcv 0.05628, holdout 0.05628. The margin is small: the error is dominated by
  // the errors-in-variables bias of noisy regressors, which no shrinkage removes (docs/beyond-the-paper.md).
  const CaseSpec& plain = caseOf(*n20, "multisine 5% noise");
  const CaseSpec& gcv = caseOf(*n20, "ridge gcv 5% noise");
  const CaseSpec& holdout = caseOf(*n20, "ridge holdout 5% noise");
  double plainSum = 0.0, gcvSum = 0.0, holdoutSum = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    plainSum += smoothStepError(runCase(plain, seed));
    const std::vector<CaseResult> g = runCase(gcv, seed);
    EXPECT_GT(g.front().fit.lambda, 0.0);
    EXPECT_EQ(g.front().fit.path.lambda.size(), static_cast<std::size_t>(kPathPoints));
    gcvSum += smoothStepError(g);
    holdoutSum += smoothStepError(runCase(holdout, seed));
  }
  EXPECT_LT(gcvSum, plainSum);
  EXPECT_LT(holdoutSum, plainSum);
}

TEST(NoiseSweep, RunsEveryLevelAtEveryRepetitionCountOverTenSeeds) {
  const LoadedStudy loaded = loadStudy("noise-sweep");
  EXPECT_EQ(loaded.study.seeds.size(), 10u);
  std::map<int, int> counts;
  for (const CaseSpec& c : loaded.study.cases) ++counts[c.identification.repetitions];
  EXPECT_EQ(counts.rbegin()->first, 100);  // M up to 100
  for (const auto& [M, n] : counts) EXPECT_EQ(n, 4) << "M = " << M;  // four noise levels
}

TEST(NoiseSweep, ErrorFallsLikeOneOverSqrtM) {
  // Theorem 2 at the 20% level: mean over seeds of the clean rms error at M = 1 and M = 100.
  // The law predicts a ratio of 10; measured 11.6 (11.55-11.75 at every level from 5% to 40%).
  // Ten seeds leave a sampling spread of some 15% on each mean: the band is 7 to 15.
  const LoadedStudy loaded = loadStudy("noise-sweep");
  const auto error = [&](const std::string& label) {
    double sum = 0.0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed)
      sum += runCase(caseOf(loaded, label), seed).front().tracking.metrics->cleanRmsError;
    return sum / 10.0;
  };
  const double ratio = error("20% repetitions=1") / error("20% repetitions=100");
  EXPECT_GT(ratio, 7.0);
  EXPECT_LT(ratio, 15.0);
}

}  // namespace
}  // namespace koopinv::app
