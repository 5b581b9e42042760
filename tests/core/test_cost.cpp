// SPDX-License-Identifier: GPL-3.0-or-later
// The cost estimate of a case (cost.h): its counts are those runCase reports, it grows with the
// operator, the horizon, the samples and the repetitions, and it names the field that drives the
// largest term in cases dominated by the experiments, the horizon and the samples. A nest of cases
// that differ only in M counts its largest M's experiments once and every member's results.
#include <gtest/gtest.h>

#include "core/cost.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

TEST(CaseCost, CountsAreThoseOfTheCase) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.identification.repetitions = 3;
  const CaseCost cost = estimateCaseCost(spec, 1);
  EXPECT_EQ(cost.experiments, runCase(spec, 1).front().experiments);  // 3 x 42
  EXPECT_EQ(cost.experiments, 126);
  EXPECT_EQ(cost.experimentSteps, 126 * 10001 + 10001);  // the experiments and the tracking run
  // The results: five series of 10,001 doubles, K and the singular values, and the labels.
  EXPECT_GE(cost.resultBytes, 5 * 10001 * 8 + 42 * 8);
  EXPECT_LT(cost.resultBytes, 5 * 10001 * 8 + 42 * 8 + 100 * 8 + 4096);
  EXPECT_GE(cost.storedBytes, 5 * 10001 * 8 + 42 * 8);
  EXPECT_GT(cost.workingBytes, 0);
  // Without a disturbance one repetition is simulated, whatever M says.
  spec.identification.disturbance = Disturbance{};
  EXPECT_EQ(estimateCaseCost(spec, 1).experimentSteps, 42 * 10001 + 10001);
}

TEST(CaseCost, BaselinesSimulateNoExperiments) {
  CaseSpec spec = testing::paperCase();
  spec.method = Method::stable_inverse;
  const CaseCost cost = estimateCaseCost(spec, 2);
  EXPECT_EQ(cost.experiments, 0);
  EXPECT_EQ(cost.experimentSteps, 10001);
  EXPECT_EQ(cost.field, "tracking.horizon");
}

TEST(CaseCost, GrowsWithTheOperatorTheHorizonAndTheSamples) {
  const CaseSpec base = testing::paperCase();
  const CaseCost cost = estimateCaseCost(base, 2);
  CaseSpec wider = base;
  wider.op.N = 200;
  CaseSpec longer = base;
  longer.tracking.horizon = 1000.0;
  CaseSpec denser = base;
  denser.identification.samples = SampleSpec{50.5, 0.01, 4951};  // to t = 100 on every grid point
  CaseSpec repeated = base;
  repeated.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  repeated.identification.repetitions = 10;
  for (const CaseSpec* spec : {&wider, &longer, &denser}) {
    const CaseCost larger = estimateCaseCost(*spec, 2);
    EXPECT_GE(larger.workingBytes, cost.workingBytes);
    EXPECT_GE(larger.resultBytes, cost.resultBytes);
    EXPECT_GE(larger.experimentSteps, cost.experimentSteps);
    EXPECT_GT(larger.workingBytes + larger.resultBytes + larger.experimentSteps,
              cost.workingBytes + cost.resultBytes + cost.experimentSteps);
  }
  EXPECT_GT(estimateCaseCost(wider, 2).workingBytes, cost.workingBytes);
  EXPECT_GT(estimateCaseCost(longer, 2).resultBytes, cost.resultBytes);
  EXPECT_GT(estimateCaseCost(denser, 2).workingBytes, cost.workingBytes);
  EXPECT_EQ(estimateCaseCost(repeated, 2).experimentSteps, 10 * 42 * 10001 + 10001);
  // Monotone along each field, not only against the paper's case.
  for (int N = 20; N <= 2000; N *= 10) {
    CaseSpec a = base, b = base;
    a.op.N = N;
    b.op.N = 2 * N;
    EXPECT_LT(estimateCaseCost(a, 2).workingBytes, estimateCaseCost(b, 2).workingBytes) << N;
  }
  for (double horizon = 100.0; horizon <= 1e4; horizon *= 10.0) {
    CaseSpec a = base, b = base;
    a.tracking.horizon = horizon;
    b.tracking.horizon = 2.0 * horizon;
    EXPECT_LT(estimateCaseCost(a, 2).workingBytes, estimateCaseCost(b, 2).workingBytes) << horizon;
    EXPECT_LT(estimateCaseCost(a, 2).storedBytes, estimateCaseCost(b, 2).storedBytes) << horizon;
  }
  for (int samples = 100; samples <= 4900; samples += 1200) {
    CaseSpec a = base, b = base;
    a.identification.samples = SampleSpec{50.5, 0.01, samples};
    b.identification.samples = SampleSpec{50.5, 0.01, samples + 50};
    // Longer experiments; more memory once O and its SVD outgrow the tracking run.
    EXPECT_LE(estimateCaseCost(a, 2).workingBytes, estimateCaseCost(b, 2).workingBytes) << samples;
    EXPECT_LT(estimateCaseCost(a, 2).experimentSteps, estimateCaseCost(b, 2).experimentSteps) << samples;
  }
  CaseSpec few = base, many = base;
  few.op.N = 400;
  many.op.N = 400;
  many.identification.samples = SampleSpec{50.5, 0.01, 4000};
  EXPECT_LT(estimateCaseCost(few, 2).workingBytes, estimateCaseCost(many, 2).workingBytes);
}

TEST(CaseCost, NamesTheFieldThatDrivesTheLargestTerm) {
  CaseSpec wide = testing::paperCase();  // 200,001 experiments of 10,001 steps
  wide.op.N = 100000;
  const CaseCost experiments = estimateCaseCost(wide, 2);
  EXPECT_EQ(experiments.field, "operator.N");
  EXPECT_EQ(experiments.driver, "200002 experiments x 10001 steps");

  CaseSpec longer = testing::paperCase();  // tracking over 10^7 grid points
  longer.tracking.horizon = 100000.0;
  const CaseCost horizon = estimateCaseCost(longer, 2);
  EXPECT_EQ(horizon.field, "tracking.horizon");
  EXPECT_EQ(horizon.driver, "1 test reference x 10000001 grid points");

  CaseSpec dense = testing::paperCase();  // O of 42 x 100,000 samples and its SVD
  dense.op.N = 1000;
  dense.identification.samples = SampleSpec{50.5, 0.01, 100000};
  dense.tracking.horizon = 100.0;
  const CaseCost samples = estimateCaseCost(dense, 2);
  EXPECT_EQ(samples.field, "identification.samples.count");

  CaseSpec repeated = testing::paperCase();
  repeated.identification.disturbance = Disturbance{0.2, 0.2, 0.01};
  repeated.identification.repetitions = 100;
  EXPECT_EQ(estimateCaseCost(repeated, 2).field, "identification.repetitions");
}

TEST(CaseCost, ANestCountsTheExperimentsItSimulates) {
  // noise-sweep's M = 1, 2, 5, 10, 20, 50, 100 at one level: the repetitions of M = 100 are
  // simulated once, 4,200 experiments instead of 188 x 42 = 7,896.
  std::vector<CaseSpec> cases;
  std::vector<std::size_t> nest;
  for (const int M : {1, 2, 5, 10, 20, 50, 100}) {
    CaseSpec spec = testing::paperCase();
    spec.identification.disturbance = Disturbance{0.2, 0.2, 0.01};
    spec.identification.repetitions = M;
    spec.label = "M=" + std::to_string(M);
    nest.push_back(cases.size());
    cases.push_back(spec);
  }
  const CaseCost largest = estimateCaseCost(cases.back(), 2);
  const CaseCost nested = estimateNestCost(cases, nest, 2);
  EXPECT_EQ(nested.experiments, 4200);
  EXPECT_EQ(nested.experiments, runCase(cases.back(), 1).front().experiments);
  EXPECT_EQ(nested.experimentSteps, 4200 * 10001 + 7 * 10001);  // once the experiments, 7 tracking runs
  EXPECT_EQ(nested.field, "identification.repetitions");
  // Each member's results and stored rows are kept: seven times those of one case.
  EXPECT_EQ(nested.resultBytes, 7 * largest.resultBytes);
  EXPECT_EQ(nested.storedBytes, 7 * largest.storedBytes);
  EXPECT_EQ(nested.storedSeriesBytes, 7 * largest.storedSeriesBytes);
  // The working memory holds the largest M's and a mean O of 42 x 100 per member, at least.
  EXPECT_GE(nested.workingBytes, largest.workingBytes);
  EXPECT_GE(nested.workingBytes - largest.workingBytes, 6 * 42 * 100 * 8);
  for (const int threads : {1, 2, 3}) {
    const CaseCost one = estimateNestCost(cases, {6}, threads), alone = estimateCaseCost(cases[6], threads);
    EXPECT_EQ(one.workingBytes, alone.workingBytes) << threads;  // a nest of one is the case
    EXPECT_EQ(one.experimentSteps, alone.experimentSteps);
    EXPECT_EQ(one.field, alone.field);
    EXPECT_EQ(one.driver, alone.driver);
  }
  // Noise-free, every member simulates one repetition: the nest too.
  for (CaseSpec& spec : cases) spec.identification.disturbance = Disturbance{};
  EXPECT_EQ(estimateNestCost(cases, nest, 2).experimentSteps, 42 * 10001 + 7 * 10001);
  CaseSpec other = cases[0];
  other.op.N = 10;
  cases.push_back(other);
  EXPECT_THROW(estimateNestCost(cases, {0, 7}, 2), std::invalid_argument);
}

TEST(CaseCost, RefusesACaseOffTheGrid) {
  CaseSpec spec = testing::paperCase();
  spec.op.dt = 0.505;
  EXPECT_THROW(estimateCaseCost(spec, 1), std::invalid_argument);
}

}  // namespace
}  // namespace koopinv
