// SPDX-License-Identifier: GPL-3.0-or-later
// Tracking with an operator (tracking.h): the metrics by hand, divergence as an outcome, and the
// tracking run's use of the plant, the basis and its stream.
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/random_stream.h"
#include "core/study.h"
#include "core/tracking.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

/// A 10-point synthetic run with y_d = 1: e = y - 1 and c = yClean - 1 are the listed offsets.
Tracking syntheticTracking() {
  Tracking tr;
  const int n = 10;
  tr.t = Eigen::RowVectorXd::LinSpaced(n, 0.0, 0.9);
  tr.yd = Eigen::RowVectorXd::Ones(n);
  tr.u = Eigen::RowVectorXd::Zero(n);
  Eigen::RowVectorXd e(n), c(n);
  e << 5.0, 0.1, -0.3, 0.2, 0.4, -0.1, 0.25, 0.0, 9.0, 7.0;
  c << -4.0, 0.0, 0.1, -0.2, 0.05, 0.0, 0.1, -0.1, 3.0, 3.0;
  tr.y = tr.yd + e;
  tr.yClean = tr.yd + c;
  return tr;
}

TEST(Tracking, MetricsByHand) {
  // Window [2, 7]: e = -0.3, 0.2, 0.4, -0.1, 0.25, 0; c = 0.1, -0.2, 0.05, 0, 0.1, -0.1.
  // Samples 0, 3, 6, 9: only 3 and 6 lie in the window, |e| = 0.2, 0.25 (the larger errors
  // 5 and 7 at samples 0 and 9 must be ignored).
  const TrackingMetrics m = trackingMetrics(syntheticTracking(), 2, 7, {0, 3, 6, 9});
  // The offsets pass through 1 + e - 1, which rounds: a few ulps of 1.
  const double ulps = 1e-15;
  EXPECT_NEAR(m.maxAbsError, 0.4, ulps);
  EXPECT_NEAR(m.rmsError, std::sqrt((0.09 + 0.04 + 0.16 + 0.01 + 0.0625) / 6), ulps);
  EXPECT_NEAR(m.cleanMaxAbsError, 0.2, ulps);
  EXPECT_NEAR(m.cleanRmsError, std::sqrt((0.01 + 0.04 + 0.0025 + 0.01 + 0.01) / 6), ulps);
  EXPECT_NEAR(m.sampleMaxAbsError, 0.25, ulps);
}

TEST(Tracking, MetricsWindowIsInclusiveAndClippedToSeries) {
  // [8, 20] is clipped to the last point 9: e = 9, 7.
  const TrackingMetrics m = trackingMetrics(syntheticTracking(), 8, 20, {9});
  EXPECT_NEAR(m.maxAbsError, 9.0, 1e-14);
  EXPECT_NEAR(m.rmsError, std::sqrt((81.0 + 49.0) / 2), 1e-14);
  EXPECT_NEAR(m.sampleMaxAbsError, 7.0, 1e-14);
  // A single point.
  EXPECT_NEAR(trackingMetrics(syntheticTracking(), 4, 4, {}).rmsError, 0.4, 1e-15);
}

TEST(Tracking, SampleMetricIsNaNWithoutSampleInWindow) {
  const TrackingMetrics m = trackingMetrics(syntheticTracking(), 2, 7, {0, 1, 8, 9});
  EXPECT_TRUE(std::isnan(m.sampleMaxAbsError));
  EXPECT_NEAR(m.maxAbsError, 0.4, 1e-15);  // the other metrics are unaffected
  EXPECT_TRUE(std::isnan(trackingMetrics(syntheticTracking(), 2, 7, {}).sampleMaxAbsError));
}

TEST(Tracking, InputMetricsByHandOverTheWholeHorizon) {
  // u on t = 0, 0.1, ..., 0.9: the largest |u| (2.5) and the steepest step (from -2.5 to 1.5
  // between t = 0.1 and 0.2: 4 / 0.1 = 40) lie before the window [5, 7]; they count all the same
  // (the preview before y_d moves is part of the input).
  Tracking tr = syntheticTracking();
  tr.u << 0.5, -2.5, 1.5, 1.0, 0.8, 0.6, 0.6, -0.4, 0.0, 0.1;
  const TrackingMetrics m = trackingMetrics(tr, 5, 7, {});
  EXPECT_EQ(m.maxAbsU, 2.5);
  // (t_(k+1) - t_k) is 0.1 to a few ulps (LinSpaced), hence the tolerance.
  EXPECT_NEAR(m.maxAbsDuDt, 40.0, 1e-12);
  // The same u inside the window only would give max |u| 0.6: the window does not apply.
  EXPECT_GT(m.maxAbsU, tr.u.segment(5, 3).cwiseAbs().maxCoeff());
  // One grid point: no slope.
  Tracking one;
  one.t = Eigen::RowVectorXd::Zero(1);
  one.yd = one.y = one.yClean = Eigen::RowVectorXd::Ones(1);
  one.u = Eigen::RowVectorXd::Constant(1, -3.0);
  const TrackingMetrics single = trackingMetrics(one, 0, 0, {});
  EXPECT_EQ(single.maxAbsU, 3.0);
  EXPECT_TRUE(std::isnan(single.maxAbsDuDt));
}

TEST(Tracking, InputMetricsOfATrackingRunAreThoseOfTheInputApplied) {
  // trackInput on the paper's plant with a given input: a ramp up to 0.8 at t = 1 s, then down
  // to -0.4 at t = 2 s (slopes 0.8 and -1.2 per second), then held. By hand: max |u| 0.8,
  // max |du/dt| 1.2.
  const CaseSpec spec = testing::paperCase();
  TrackingPlan plan;
  plan.step = 0.01;
  plan.horizonSteps = 400;
  plan.windowBegin = 300;
  plan.windowEnd = 400;
  plan.hold = Hold::foh;
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  Eigen::RowVectorXd u(plan.horizonSteps + 1);
  for (Eigen::Index k = 0; k <= plan.horizonSteps; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    u(k) = t <= 1.0 ? 0.8 * t : t <= 2.0 ? 0.8 - 1.2 * (t - 1.0) : -0.4;
  }
  const Tracking tr = trackInput(spec.plant, disc, spec.reference, u, plan, 0);
  ASSERT_TRUE(tr.metrics.has_value());
  EXPECT_NEAR(tr.metrics->maxAbsU, 0.8, 1e-15);
  EXPECT_NEAR(tr.metrics->maxAbsDuDt, 1.2, 1e-9);  // differences of values near 1 over 0.01: ulps / 0.01
  // Bit for bit the definition over the stored series.
  EXPECT_EQ(tr.metrics->maxAbsU, tr.u.cwiseAbs().maxCoeff());
}

TEST(Tracking, MetricsRejectEmptyWindow) {
  EXPECT_THROW(trackingMetrics(syntheticTracking(), 10, 12, {}), std::invalid_argument);
  EXPECT_THROW(trackingMetrics(syntheticTracking(), 5, 4, {}), std::invalid_argument);
  EXPECT_THROW(trackingMetrics(syntheticTracking(), -1, 4, {}), std::invalid_argument);
}

/// The tracking plan runCase builds for the paper's case.
TrackingPlan paperTrackingPlan() {
  TrackingPlan plan;
  plan.step = 0.01;
  plan.horizonSteps = 10000;
  plan.dtSteps = 50;
  plan.windowBegin = 5050;
  plan.windowEnd = 10000;
  for (int j = 0; j < 100; ++j) plan.sampleSteps.push_back(5050 + 50 * j);
  plan.divergenceBound = 1e6;
  plan.hold = Hold::foh;
  return plan;
}

Eigen::MatrixXd paperBasis() {
  const CaseSpec spec = testing::paperCase();
  return basisOnGrid(spec.reference, OperatorShape{20, 0.5, 2}, 0.01, 50, 10000);
}

TEST(Tracking, HugeOperatorDivergesWithTimeAndNoMetrics) {
  const CaseSpec spec = testing::paperCase();
  const Eigen::VectorXd K = 1e9 * runCase(spec, 1).front().fit.K;
  const TrackingPlan plan = paperTrackingPlan();
  const Eigen::MatrixXd basis = paperBasis();
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const Tracking tr = trackReference(spec.plant, disc, spec.reference, basis, K, plan, 1);
  ASSERT_TRUE(tr.diverged);
  EXPECT_FALSE(tr.metrics.has_value());

  // The expected index: the first k with |u_k| or |y_k| above 1e6 max|y_d| over the horizon,
  // from the unbounded run of the same input.
  const double bound =
      1e6 * referenceOnGrid(spec.reference, plan.step, 0, plan.horizonSteps, 0).cwiseAbs().maxCoeff();
  const Eigen::MatrixXd u = operatorInput(K, basis);
  BatchRequest request;
  request.inputs = &u;
  request.steps = plan.horizonSteps;
  for (Eigen::Index k = 0; k <= plan.horizonSteps; ++k) request.recordAt.push_back(k);
  request.divergenceBound = std::numeric_limits<double>::infinity();
  const BatchResult free = simulateBatch(spec.plant, disc, request);
  Eigen::Index expected = -1;
  for (Eigen::Index k = 0; k <= plan.horizonSteps && expected < 0; ++k)
    if (std::abs(u(0, k)) > bound || std::abs(free.measured(0, k)) > bound) expected = k;
  ASSERT_GE(expected, 0);
  EXPECT_DOUBLE_EQ(tr.divergedAt, static_cast<double>(expected) * plan.step);
  // The series end at the last good point.
  EXPECT_EQ(tr.t.size(), expected);
  EXPECT_EQ(tr.u.size(), expected);
  EXPECT_EQ(tr.y.size(), expected);
  EXPECT_EQ(tr.yClean.size(), expected);
  EXPECT_EQ(tr.yd.size(), expected);
}

TEST(Tracking, AnalyticOperatorTracksTheReference) {
  // K for sum_i K_i c_i = 1 / G(j w) using only the shifts d = 0 and d = 1 (c = 1 and e^(-j w dt)):
  // K_0 + K_1 cos(w dt) = Re(1/G), -K_1 sin(w dt) = Im(1/G). Independent of identification.
  const CaseSpec spec = testing::paperCase();
  const double w = 0.1, dt = 0.5;
  const std::complex<double> inverse =
      1.0 / testing::transferFunction(spec.plant, std::complex<double>(0.0, w));
  Eigen::VectorXd K = Eigen::VectorXd::Zero(42);
  K(20) = -inverse.imag() / std::sin(w * dt);  // entry 20: d = 1
  K(19) = inverse.real() - K(20) * std::cos(w * dt);  // entry 19: d = 0
  const TrackingPlan plan = paperTrackingPlan();
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const Tracking tr = trackReference(spec.plant, disc, spec.reference, paperBasis(), K, plan, 1);
  ASSERT_TRUE(tr.metrics.has_value());
  // After the transient (e^(-0.5 * 50.5) ~ 1e-11 of ~|K|) only the first-order hold of the
  // sampled input errs, ~ w^2 h^2 / 12 = 8e-8 relative: 1e-6.
  EXPECT_LT(tr.metrics->maxAbsError, 1e-6);
  EXPECT_EQ(tr.metrics->maxAbsError, tr.metrics->cleanMaxAbsError);  // no disturbance
  // The run is long enough to show the transient: the error before the window is far larger.
  EXPECT_GT(std::abs(tr.y(100) - tr.yd(100)), 1e-3);
}

TEST(Tracking, OutputNoiseUsesTheTrackingStream) {
  const CaseSpec spec = testing::paperCase();
  TrackingPlan plan = paperTrackingPlan();
  plan.disturbance = Disturbance{0.0, 0.05, 0.02};
  const Eigen::VectorXd K = runCase(spec, 1).front().fit.K;
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const std::uint64_t seed = 9;
  const Tracking tr = trackReference(spec.plant, disc, spec.reference, paperBasis(), K, plan,
                                     streamKey(seed, Phase::tracking, 0, 0));
  const std::uint64_t key = streamKey(seed, Phase::tracking, 0, 0);
  for (Eigen::Index k = 5000; k <= 5100; ++k) {
    const double ratio = (tr.y(k) - tr.yClean(k)) / (0.05 * std::abs(tr.yClean(k)));
    // Recovering xi from y - Cx: ulps of |Cx| relative to 0.05 |Cx|, ~1e-14.
    EXPECT_NEAR(ratio, uniformVariate(key, Channel::measurement, static_cast<std::uint64_t>(k / 2)), 1e-12);
  }
}

TEST(Tracking, RejectsInconsistentInputs) {
  const CaseSpec spec = testing::paperCase();
  const TrackingPlan plan = paperTrackingPlan();
  const Eigen::VectorXd K = Eigen::VectorXd::Zero(42);
  const Eigen::MatrixXd basis = paperBasis();
  const Discretisation zoh = discretise(spec.plant, plan.step, Hold::zoh);
  EXPECT_THROW(trackReference(spec.plant, zoh, spec.reference, basis, K, plan, 1), std::invalid_argument);
  const Discretisation foh = discretise(spec.plant, plan.step, Hold::foh);
  EXPECT_THROW(trackReference(spec.plant, foh, spec.reference, basis.leftCols(5000), K, plan, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace koopinv
