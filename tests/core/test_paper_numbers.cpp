// SPDX-License-Identifier: GPL-3.0-or-later
// The product's acceptance numbers: the paper's three studies (assets/studies/paper-*.json)
// computed by runCase. Bands, not golden digits: each is set around the value measured on the
// reference implementation (seeds 1..20; quoted below) from what the physics allows, wide
// enough for a harmless change of round-off or of a stream, narrow enough to catch a changed
// method, a lost disturbance or a broken Monte Carlo average.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

constexpr int kSeeds = 20;  // runCase takes ~5 ms per experiment set: 20 seeds are cheap

struct Means {
  double maxAbsError = 0.0, cleanMaxAbsError = 0.0, sampleMaxAbsError = 0.0;
};

/// Metric means over seeds 1..kSeeds; every run must succeed.
Means meansOverSeeds(const CaseSpec& spec) {
  Means m;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const CaseResult r = runCase(spec, seed).front();
    EXPECT_EQ(r.status, CaseStatus::ok) << "seed " << seed;
    if (!r.tracking.metrics) continue;
    m.maxAbsError += r.tracking.metrics->maxAbsError / kSeeds;
    m.cleanMaxAbsError += r.tracking.metrics->cleanMaxAbsError / kSeeds;
    m.sampleMaxAbsError += r.tracking.metrics->sampleMaxAbsError / kSeeds;
  }
  return m;
}

TEST(PaperNumbers, NominalTracksToRoundOff) {
  const CaseResult r = runCase(testing::paperCase(), 1).front();
  ASSERT_TRUE(r.tracking.metrics.has_value());
  EXPECT_EQ(r.fit.rank, 2);
  // Measured 8.7e-12: the transient (e^(-0.5 * 50.5)) and the first-order hold of the sampled
  // sine, both captured in K by identification. 1e-8 is the product's promise.
  EXPECT_LE(r.tracking.metrics->maxAbsError, 1e-8);
}

TEST(PaperNumbers, PartitionIdentifiedFohTrackedIsAbout4e6) {
  CaseSpec spec = testing::paperCase();
  spec.simulation.identifyWith = Hold::partition;
  spec.simulation.trackWith = Hold::foh;
  const CaseResult r = runCase(spec, 1).front();
  ASSERT_TRUE(r.tracking.metrics.has_value());
  // The paper's partition method is off by ~4e-6 (measured 4.3e-6, an O(step^2) output error on
  // this relative-degree-2 plant). [1e-6, 1e-5] keeps a factor ~2.5-4 either side.
  EXPECT_GE(r.tracking.metrics->maxAbsError, 1e-6);
  EXPECT_LE(r.tracking.metrics->maxAbsError, 1e-5);
}

TEST(PaperNumbers, DisturbedMeansOverSeeds) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.tracking.disturbance = Disturbance{0.05, 0.05, 0.01};
  const Means m = meansOverSeeds(spec);
  // Noise-free part of the output: measured 0.003154. The identification noise perturbs K by a
  // few 1e-3; [0.0015, 0.006] is a factor 2 either side.
  EXPECT_GE(m.cleanMaxAbsError, 0.0015);
  EXPECT_LE(m.cleanMaxAbsError, 0.006);
  // Measured error on the fine grid: measured 0.05119. The 5% output noise alone reaches
  // 0.05 |y| ~ 0.05 somewhere in 4951 points, plus the clean error: just above 0.05, not below it as the paper states.
  EXPECT_GE(m.maxAbsError, 0.050);
  EXPECT_LE(m.maxAbsError, 0.054);
  // At the paper's 100 sample points only: measured 0.04622, the paper's "< 0.05".
  EXPECT_GE(m.sampleMaxAbsError, 0.040);
  EXPECT_LE(m.sampleMaxAbsError, 0.050);
}

TEST(PaperNumbers, MonteCarloErrorFallsAsOneOverSqrtM) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.2, 0.2, 0.01};  // tracking stays undisturbed
  double mean[3] = {0.0, 0.0, 0.0};
  const int repetitions[3] = {1, 5, 10};
  for (int i = 0; i < 3; ++i) {
    spec.identification.repetitions = repetitions[i];
    mean[i] = meansOverSeeds(spec).maxAbsError;
  }
  // Measured: M = 1: 4.28e-3, M = 5: 2.07e-3, M = 10: 1.38e-3.
  EXPECT_GT(mean[0], mean[1]);
  EXPECT_GT(mean[1], mean[2]);
  // Theorem 2: the averaged O errs like 1/sqrt(M), so M = 1 / M = 10 ~ sqrt(10) = 3.2 (measured
  // 3.1); [2, 5] tolerates the sampling error of 20 seeds and would catch no averaging (1) or
  // a 1/M law (10).
  const double ratio = mean[0] / mean[2];
  EXPECT_GE(ratio, 2.0);
  EXPECT_LE(ratio, 5.0);
  // Absolute levels, a factor ~1.5-2 either side of the measured means.
  EXPECT_GE(mean[0], 2e-3);
  EXPECT_LE(mean[0], 6e-3);
  EXPECT_GE(mean[2], 6e-4);
  EXPECT_LE(mean[2], 2e-3);
}

}  // namespace
}  // namespace koopinv
