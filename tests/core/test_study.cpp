// SPDX-License-Identifier: GPL-3.0-or-later
// One case computed (study.h): runCase replayed bit for bit, diverged as an outcome, off-grid
// cases refused.
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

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

}  // namespace
}  // namespace koopinv
