// SPDX-License-Identifier: GPL-3.0-or-later
// Discretisation and batch simulation (simulation.h): closed forms, the properties of a linear
// time-invariant simulator, disturbance semantics, divergence and grid checks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/random_stream.h"
#include "core/simulation.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Simulates every row of `inputs` over all its columns, recording every grid point.
BatchResult simulate(const Plant& plant, const Discretisation& d, const Eigen::MatrixXd& inputs,
                     const Disturbance& disturbance = {}, std::vector<std::uint64_t> streams = {},
                     double bound = kInf) {
  BatchRequest request;
  request.inputs = &inputs;
  request.steps = inputs.cols() - 1;
  for (Eigen::Index k = 0; k < inputs.cols(); ++k) request.recordAt.push_back(k);
  request.disturbance = disturbance;
  request.streams = std::move(streams);
  request.divergenceBound = bound;
  return simulateBatch(plant, d, request);
}

/// A 1 x (K+1) input sampled from f on the grid k step.
template <class F>
Eigen::MatrixXd sampled(F f, double step, Eigen::Index K) {
  Eigen::MatrixXd u(1, K + 1);
  for (Eigen::Index k = 0; k <= K; ++k) u(0, k) = f(static_cast<double>(k) * step);
  return u;
}

/// dx/dt = -a x + b u + g w, y = x.
Plant firstOrderLag(double a, double b, double g) {
  Plant p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -a);
  p.B = Eigen::VectorXd::Constant(1, b);
  p.C = Eigen::RowVectorXd::Constant(1, 1.0);
  p.G = Eigen::VectorXd::Constant(1, g);
  p.x0 = Eigen::VectorXd::Zero(1);
  return p;
}

/// x1' = x2, x2' = u + w, y = x1 (A singular).
Plant doubleIntegrator() {
  Plant p;
  p.A = Eigen::MatrixXd::Zero(2, 2);
  p.A(0, 1) = 1.0;
  p.B = Eigen::Vector2d(0.0, 1.0);
  p.C = Eigen::RowVector2d(1.0, 0.0);
  p.G = Eigen::Vector2d(1.0, 1.0);
  p.x0 = Eigen::Vector2d::Zero();
  return p;
}

// Closed forms of the matrices are evaluated in a different order than the exponential of the
// augmented matrix (Pade + scaling and squaring), so they agree to round-off of entries of size
// <= 1: 1e-12 absolute, as the brief requires, with ample room.
constexpr double kClosedForm = 1e-12;

TEST(Simulation, FohMatchesClosedFormForFirstOrderLag) {
  const double a = 2.0, b = 3.0, g = 0.5, h = 0.1;
  const Plant p = firstOrderLag(a, b, g);
  const double e = std::exp(-a * h);
  const double gz = b * (1 - e) / a;                                // int_0^h e^(-a s) ds b
  const double now = b * (1 - e * (1 + a * h)) / (a * a * h);       // (1/h) int s e^(-a s) ds b
  const double next = gz - now;
  const Discretisation foh = discretise(p, h, Hold::foh);
  EXPECT_NEAR(foh.Phi(0, 0), e, kClosedForm);
  EXPECT_NEAR(foh.inputNow(0), now, kClosedForm);
  EXPECT_NEAR(foh.inputNext(0), next, kClosedForm);
  EXPECT_NEAR(foh.disturbance(0), g * (1 - e) / a, kClosedForm);

  const Discretisation zoh = discretise(p, h, Hold::zoh);
  EXPECT_NEAR(zoh.Phi(0, 0), e, kClosedForm);
  EXPECT_NEAR(zoh.inputNow(0), gz, kClosedForm);
  EXPECT_EQ(zoh.inputNext(0), 0.0);

  const Discretisation partition = discretise(p, h, Hold::partition);
  EXPECT_NEAR(partition.inputNow(0), e * b * h, kClosedForm);
  EXPECT_EQ(partition.inputNext(0), 0.0);
  EXPECT_NEAR(partition.disturbance(0), e * g * h, kClosedForm);
}

TEST(Simulation, FohMatchesClosedFormForDoubleIntegrator) {
  const double h = 0.25;
  const Plant p = doubleIntegrator();
  const Discretisation foh = discretise(p, h, Hold::foh);
  Eigen::Matrix2d Phi;
  Phi << 1, h, 0, 1;
  EXPECT_LT((foh.Phi - Phi).norm(), kClosedForm);
  // Gz = (h^2/2, h), Gr = int_0^h (h - s, 1) s/h ds = (h^2/6, h/2): now = Gz - Gr, next = Gr.
  EXPECT_LT((foh.inputNow - Eigen::Vector2d(h * h / 3, h / 2)).norm(), kClosedForm);
  EXPECT_LT((foh.inputNext - Eigen::Vector2d(h * h / 6, h / 2)).norm(), kClosedForm);
  EXPECT_LT((foh.disturbance - Eigen::Vector2d(h + h * h / 2, h)).norm(), kClosedForm);
  const Discretisation zoh = discretise(p, h, Hold::zoh);
  EXPECT_LT((zoh.inputNow - Eigen::Vector2d(h * h / 2, h)).norm(), kClosedForm);
  EXPECT_EQ(zoh.inputNext, Eigen::VectorXd::Zero(2));
}

TEST(Simulation, FohIsExactForRampAndZohForStep) {
  const double a = 2.0, b = 3.0, h = 0.01, x0 = 0.7;
  const Eigen::Index K = 500;
  Plant lag = firstOrderLag(a, b, 0.0);
  lag.x0(0) = x0;
  const Plant di = doubleIntegrator();
  const Eigen::MatrixXd ramp = sampled([](double t) { return t; }, h, K);
  const Eigen::MatrixXd step = Eigen::MatrixXd::Ones(1, K + 1);
  const BatchResult lagRamp = simulate(lag, discretise(lag, h, Hold::foh), ramp);
  const BatchResult diRamp = simulate(di, discretise(di, h, Hold::foh), ramp);
  const BatchResult lagStep = simulate(lag, discretise(lag, h, Hold::zoh), step);
  const BatchResult diStep = simulate(di, discretise(di, h, Hold::zoh), step);
  for (Eigen::Index k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * h;
    const double decay = std::exp(-a * t);
    // The inputs are exactly piecewise linear (constant), so the only error is round-off
    // accumulated over <= 500 steps of a stable or marginally stable recursion: 1e-12 relative.
    const double lagRampExact = x0 * decay + b * (t / a - (1 - decay) / (a * a));
    EXPECT_NEAR(lagRamp.clean(0, k), lagRampExact, 1e-12 * std::max(1.0, std::abs(lagRampExact)));
    EXPECT_NEAR(diRamp.clean(0, k), t * t * t / 6, 1e-12 * std::max(1.0, t * t * t / 6));
    const double lagStepExact = x0 * decay + b * (1 - decay) / a;
    EXPECT_NEAR(lagStep.clean(0, k), lagStepExact, 1e-12 * std::max(1.0, lagStepExact));
    EXPECT_NEAR(diStep.clean(0, k), t * t / 2, 1e-12 * std::max(1.0, t * t / 2));
  }
}

TEST(Simulation, FohSineResponseWithinInterpolationError) {
  const double a = 2.0, b = 3.0, w = 1.0, h = 0.01;
  const Eigen::Index K = 1000;
  const Plant lag = firstOrderLag(a, b, 0.0);
  const Eigen::MatrixXd u = sampled([w](double t) { return std::sin(w * t); }, h, K);
  const BatchResult foh = simulate(lag, discretise(lag, h, Hold::foh), u);
  const BatchResult zoh = simulate(lag, discretise(lag, h, Hold::zoh), u);
  // FOH simulates the linear interpolant of u exactly; it is within w^2 h^2 / 8 of the sine,
  // and the lag's impulse response has L1 norm b / a: that bounds the error.
  const double bound = b / a * w * w * h * h / 8;
  double fohError = 0.0, zohError = 0.0;
  for (Eigen::Index k = 0; k <= K; ++k) {
    const double t = static_cast<double>(k) * h;
    const double exact =
        b / (a * a + w * w) * (a * std::sin(w * t) - w * std::cos(w * t) + w * std::exp(-a * t));
    fohError = std::max(fohError, std::abs(foh.clean(0, k) - exact));
    zohError = std::max(zohError, std::abs(zoh.clean(0, k) - exact));
  }
  EXPECT_LE(fohError, bound);
  EXPECT_GT(zohError, 10 * bound);  // ZOH lags by h/2: an O(h) error, not O(h^2)
}

TEST(Simulation, ExponentialOfHalfStepSquaredEqualsFullStep) {
  for (const Plant& p : {testing::paperPlant(), doubleIntegrator()}) {
    const double h = 0.5;
    const Discretisation full = discretise(p, h, Hold::zoh);
    const Discretisation half = discretise(p, h / 2, Hold::zoh);
    // Entries of e^(A h) are O(1); Pade with scaling and squaring is accurate to a few eps
    // per entry, so 1e-14 in the Frobenius norm of a 4 x 4 matrix is tight but safe.
    EXPECT_LT((full.Phi - half.Phi * half.Phi).norm(), 1e-14);
    // The same semigroup for the ZOH input vector: Gz(h) = Gz(h/2) + e^(A h/2) Gz(h/2).
    EXPECT_LT((full.inputNow - (half.inputNow + half.Phi * half.inputNow)).norm(), 1e-14);
  }
}

TEST(Simulation, Superposition) {
  const Plant p = testing::paperPlant();
  const double h = 0.01, alpha = 2.5, beta = -0.7;
  const Eigen::Index K = 2000;
  const Eigen::MatrixXd u1 = sampled([](double t) { return std::sin(0.3 * t); }, h, K);
  const Eigen::MatrixXd u2 = sampled([](double t) { return std::cos(1.7 * t) + 0.2 * t; }, h, K);
  for (Hold method : {Hold::foh, Hold::zoh, Hold::partition}) {
    const Discretisation d = discretise(p, h, method);
    const Eigen::MatrixXd y1 = simulate(p, d, u1).clean;
    const Eigen::MatrixXd y2 = simulate(p, d, u2).clean;
    const Eigen::MatrixXd y12 = simulate(p, d, alpha * u1 + beta * u2).clean;
    // Round-off of a stable linear recursion: ~eps per step relative to the signal size.
    const double scale = (alpha * y1).cwiseAbs().maxCoeff() + (beta * y2).cwiseAbs().maxCoeff();
    EXPECT_LT((y12 - (alpha * y1 + beta * y2)).cwiseAbs().maxCoeff(), 1e-12 * scale)
        << holdName(method);
  }
}

TEST(Simulation, TimeInvariance) {
  const Plant p = testing::paperPlant();
  const double h = 0.01;
  const Eigen::Index K = 1500, s = 37;
  // u_0 = 0, so the zero-padded sequence is the delayed input also under first-order hold (a
  // non-zero u_0 would add a ramp from 0 over the step before the delay ends).
  const Eigen::MatrixXd u = sampled([](double t) { return std::sin(0.4 * t) + 0.1 * t; }, h, K);
  Eigen::MatrixXd delayed = Eigen::MatrixXd::Zero(1, K + 1);
  delayed.rightCols(K + 1 - s) = u.leftCols(K + 1 - s);
  for (Hold method : {Hold::foh, Hold::zoh, Hold::partition}) {
    const Discretisation d = discretise(p, h, method);
    const Eigen::MatrixXd y = simulate(p, d, u).clean;
    const Eigen::MatrixXd yd = simulate(p, d, delayed).clean;
    // Exact: from x0 = 0 with zero input the state stays exactly zero, and after the delay the
    // same arithmetic runs on the same numbers.
    EXPECT_TRUE(testing::sameBits(yd.leftCols(s), Eigen::MatrixXd::Zero(1, s))) << holdName(method);
    EXPECT_TRUE(testing::sameBits(yd.rightCols(K + 1 - s), y.leftCols(K + 1 - s))) << holdName(method);
  }
}

TEST(Simulation, PartitionDiffersFromFohByOrderStep) {
  // The left Riemann sum errs in the state by about (h/2) B u(t) after the transient
  // (Euler-Maclaurin), i.e. O(h); in the output that term is (h/2) C B u(t). For relative
  // degree 1 (C B != 0) the output difference is O(h): halving the step halves it. For the
  // paper's plant (r = 2, C B = 0) the O(h) term is invisible in y and the difference is O(h^2):
  // halving the step quarters it.
  const auto difference = [](const Plant& p, double h) {
    const Eigen::Index K = wholeSteps(100.0, h), from = wholeSteps(50.0, h);
    const Eigen::MatrixXd u = sampled([](double t) { return std::sin(0.1 * t); }, h, K);
    const Eigen::MatrixXd foh = simulate(p, discretise(p, h, Hold::foh), u).clean;
    const Eigen::MatrixXd partition = simulate(p, discretise(p, h, Hold::partition), u).clean;
    return (foh - partition).rightCols(K + 1 - from).cwiseAbs().maxCoeff();
  };
  const Plant lag = firstOrderLag(2.0, 3.0, 0.0);
  const Plant paper = testing::paperPlant();
  // Ratios are 2 or 4 up to O(h) corrections (< 1% here); 10% keeps the two orders apart.
  EXPECT_NEAR(difference(lag, 0.01) / difference(lag, 0.005), 2.0, 0.2);
  EXPECT_NEAR(difference(paper, 0.01) / difference(paper, 0.005), 4.0, 0.4);
  // The relative-degree-1 bias: (h/2) |C B| max|u| = 0.015 on an output of amplitude
  // 3 / sqrt(4.01) = 1.5, i.e. ~1% (the paper's "visible bias" of its partition method); 20% for the O(h^2) remainder.
  EXPECT_NEAR(difference(lag, 0.01), 0.5 * 0.01 * 3.0, 0.2 * 0.015);

  // Through runCase (about 4e-6 on the paper plant after the transient). The interval
  // is a factor ~4-5 either side of the documented value: it catches a changed method (FOH
  // everywhere gives ~1e-11, ZOH ~1e-3) but not a harmless change in the last digit.
  CaseSpec spec = testing::paperCase();
  spec.simulation.identifyWith = Hold::partition;
  const CaseResult result = runCase(spec, 1).front();
  ASSERT_TRUE(result.tracking.metrics.has_value());
  EXPECT_GE(result.tracking.metrics->maxAbsError, 1e-6);
  EXPECT_LE(result.tracking.metrics->maxAbsError, 2e-5);
}

TEST(Simulation, ExperimentIsIndependentOfItsBatch) {
  const Plant p = testing::paperPlant();
  const double h = 0.01;
  const Eigen::Index K = 800, m = 13;  // one full block of 8 and a remainder of 5
  Eigen::MatrixXd U(m, K + 1);
  std::vector<std::uint64_t> streams;
  for (Eigen::Index j = 0; j < m; ++j) {
    U.row(j) = sampled([j](double t) { return std::sin((0.1 + 0.05 * j) * t + j); }, h, K);
    streams.push_back(streamKey(5, Phase::identification, 0, static_cast<std::uint64_t>(j)));
  }
  const Disturbance quiet;
  const Disturbance noisy{0.2, 0.1, 0.03};
  for (Hold method : {Hold::foh, Hold::partition}) {
    const Discretisation d = discretise(p, h, method);
    for (const Disturbance& dist : {quiet, noisy}) {
      const BatchResult batch = simulate(p, d, U, dist, streams);
      for (Eigen::Index j : {0, 3, 7, 8, 12}) {  // in the full block and in the remainder
        const BatchResult alone = simulate(p, d, U.row(j), dist, {streams[static_cast<std::size_t>(j)]});
        EXPECT_TRUE(testing::sameBits(alone.measured.row(0), batch.measured.row(j))) << "experiment " << j;
        EXPECT_TRUE(testing::sameBits(alone.clean.row(0), batch.clean.row(j))) << "experiment " << j;
      }
    }
  }
}

TEST(Simulation, ProcessDisturbanceOnlyLeavesMeasurementNoiseFree) {
  const Plant p = testing::paperPlant();
  const double h = 0.01;
  const Eigen::MatrixXd u = sampled([](double t) { return std::sin(0.5 * t); }, h, 1000);
  const Discretisation d = discretise(p, h, Hold::foh);
  const BatchResult disturbed = simulate(p, d, u, Disturbance{0.3, 0.0, 0.01}, {streamKey(1, Phase::tracking, 0, 0)});
  EXPECT_TRUE(testing::sameBits(disturbed.measured, disturbed.clean));
  // ... but w does act on the state.
  EXPECT_GT((disturbed.clean - simulate(p, d, u).clean).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Simulation, ProcessDisturbanceIsScaledByInputAndHeld) {
  // x' = w, y = x (B = 0): x_(k+1) - x_k = h w_k = h a_w |u_k| xi_w(floor(k / holdSteps)).
  Plant p;
  p.A = Eigen::MatrixXd::Zero(1, 1);
  p.B = Eigen::VectorXd::Zero(1);
  p.C = Eigen::RowVectorXd::Ones(1);
  p.G = Eigen::VectorXd::Ones(1);
  p.x0 = Eigen::VectorXd::Zero(1);
  const double h = 0.01, aw = 0.4;
  const std::uint64_t key = streamKey(3, Phase::identification, 2, 1);
  const Eigen::MatrixXd u = sampled([](double t) { return -1.0 - t; }, h, 200);
  const BatchResult r = simulate(p, discretise(p, h, Hold::foh), u, Disturbance{aw, 0.0, 0.04}, {key});
  for (Eigen::Index k = 0; k < 200; ++k) {
    const double xi = uniformVariate(key, Channel::process, static_cast<std::uint64_t>(k / 4));
    // Round-off of one addition to a state of size <= 1: 1e-15 absolute on increments ~ 1e-2.
    EXPECT_NEAR(r.clean(0, k + 1) - r.clean(0, k), h * aw * std::abs(u(0, k)) * xi, 1e-15) << "k " << k;
  }
}

TEST(Simulation, OutputNoiseIsBoundedByRelativeLevel) {
  const Plant p = testing::paperPlant();
  const double h = 0.01, ah = 0.05;
  const Eigen::MatrixXd u = sampled([](double t) { return std::sin(0.5 * t); }, h, 2000);
  const Discretisation d = discretise(p, h, Hold::foh);
  const BatchResult r = simulate(p, d, u, Disturbance{0.0, ah, 0.01}, {streamKey(1, Phase::tracking, 0, 0)});
  // The noise does not feed back into the state.
  EXPECT_TRUE(testing::sameBits(r.clean, simulate(p, d, u).clean));
  double largest = 0.0;
  for (Eigen::Index k = 0; k < r.clean.cols(); ++k) {
    const double y = r.measured(0, k), cx = r.clean(0, k);
    // |y - Cx| <= a_h |Cx|, up to the rounding of the sum y = Cx + a_h |Cx| xi (one ulp of |Cx|).
    EXPECT_LE(std::abs(y - cx), ah * std::abs(cx) + 2e-16 * std::abs(cx)) << "k " << k;
    if (cx != 0.0) largest = std::max(largest, std::abs(y - cx) / (ah * std::abs(cx)));
  }
  EXPECT_GT(largest, 0.99);  // the bound is reached: the level is a_h, not less
}

TEST(Simulation, OutputNoiseVariatesAreHeldOverHoldTime) {
  const Plant p = testing::paperPlant();
  const double h = 0.01, ah = 0.05;
  const std::uint64_t key = streamKey(4, Phase::tracking, 0, 0);
  const Eigen::MatrixXd u = sampled([](double t) { return std::sin(0.5 * t) + 1.0; }, h, 500);
  const BatchResult r = simulate(p, discretise(p, h, Hold::foh), u, Disturbance{0.0, ah, 0.05}, {key});
  for (Eigen::Index k = 1; k <= 500; ++k) {  // k = 0: C x0 = 0, no ratio
    const double ratio = (r.measured(0, k) - r.clean(0, k)) / (ah * std::abs(r.clean(0, k)));
    // Recovering xi from y - Cx loses the ulps of Cx relative to a_h |Cx|: ~1e-14.
    EXPECT_NEAR(ratio, uniformVariate(key, Channel::measurement, static_cast<std::uint64_t>(k / 5)), 1e-12)
        << "k " << k;
  }
}

TEST(Simulation, HugeInputDivergesAtItsGridIndex) {
  const Plant p = testing::paperPlant();
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(2, 101);
  u(1, 37) = 1e9;
  const BatchResult r = simulate(p, discretise(p, 0.01, Hold::foh), u, {}, {}, 1e6);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.divergedAt, 37);
  u(1, 37) = std::numeric_limits<double>::quiet_NaN();
  const BatchResult nan = simulate(p, discretise(p, 0.01, Hold::foh), u, {}, {}, 1e6);
  EXPECT_TRUE(nan.diverged);
  EXPECT_EQ(nan.divergedAt, 37);
}

TEST(Simulation, UnstablePlantDivergesAtItsGridIndex) {
  // x' = x, x0 = 1: y_k = e^(0.01 k) passes 1000 between k = 690 (992.3) and 691 (1002.2);
  // the margins dwarf the round-off of 691 multiplications.
  Plant p = firstOrderLag(-1.0, 1.0, 0.0);
  p.x0(0) = 1.0;
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(1, 1001);
  const BatchResult r = simulate(p, discretise(p, 0.01, Hold::foh), u, {}, {}, 1000.0);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.divergedAt, 691);
  const BatchResult unbounded = simulate(p, discretise(p, 0.01, Hold::foh), u);
  EXPECT_FALSE(unbounded.diverged);
  EXPECT_EQ(unbounded.divergedAt, -1);
  EXPECT_NEAR(unbounded.clean(0, 1000), std::exp(10.0), 1e-11 * std::exp(10.0));  // round-off
}

TEST(Simulation, WholeSteps) {
  EXPECT_EQ(wholeSteps(0.5, 0.01), 50);
  EXPECT_EQ(wholeSteps(50.5, 0.01), 5050);
  EXPECT_EQ(wholeSteps(100.0, 0.01), 10000);
  EXPECT_EQ(wholeSteps(0.0, 0.01), 0);
  EXPECT_EQ(wholeSteps(0.505, 0.01), -1);
  EXPECT_EQ(wholeSteps(0.015, 0.01), -1);
  EXPECT_EQ(wholeSteps(-0.5, 0.01), -1);
  EXPECT_EQ(wholeSteps(0.5, 0.0), -1);
  EXPECT_EQ(wholeSteps(kInf, 0.01), -1);
}

TEST(Simulation, InconsistentRequestsThrow) {
  const Plant p = testing::paperPlant();
  const Discretisation d = discretise(p, 0.01, Hold::foh);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Ones(1, 11);
  const auto request = [&] {
    BatchRequest r;
    r.inputs = &u;
    r.steps = 10;
    r.recordAt = {0, 5, 10};
    return r;
  };
  BatchRequest r = request();
  EXPECT_NO_THROW(simulateBatch(p, d, r));
  r.inputs = nullptr;
  EXPECT_THROW(simulateBatch(p, d, r), std::invalid_argument);
  r = request();
  r.steps = 11;  // beyond the inputs
  EXPECT_THROW(simulateBatch(p, d, r), std::invalid_argument);
  r = request();
  r.recordAt = {0, 5, 5};
  EXPECT_THROW(simulateBatch(p, d, r), std::invalid_argument);
  r = request();
  r.disturbance = Disturbance{0.1, 0.0, 0.015};  // hold not a whole number of steps
  r.streams = {1};
  EXPECT_THROW(simulateBatch(p, d, r), std::invalid_argument);
  r = request();
  r.disturbance = Disturbance{0.1, 0.0, 0.01};  // no stream for the experiment
  EXPECT_THROW(simulateBatch(p, d, r), std::invalid_argument);
  EXPECT_THROW(discretise(p, 0.0, Hold::foh), std::invalid_argument);
}

TEST(Simulation, OneInputIsTheBatchOfOneExperiment) {
  // simulateInput (tracking, the rig playing a feedforward input) is the batch of that one
  // experiment recorded at every grid point, bit for bit, noise and divergence included.
  const Plant p = testing::paperPlant();
  const double h = 0.01;
  const Eigen::RowVectorXd u = sampled([](double t) { return std::sin(0.3 * t) + 0.2; }, h, 500);
  const Discretisation d = discretise(p, h, Hold::foh);
  const std::uint64_t stream = streamKey(2, Phase::tracking, 0, 1);
  for (const Disturbance& dist : {Disturbance{}, Disturbance{0.1, 0.05, 0.02}}) {
    const BatchResult one = simulateInput(p, d, u, dist, stream, kInf);
    const BatchResult batch = simulate(p, d, u, dist, {stream});
    ASSERT_EQ(one.measured.cols(), u.size());
    EXPECT_TRUE(testing::sameBits(one.measured, batch.measured));
    EXPECT_TRUE(testing::sameBits(one.clean, batch.clean));
    EXPECT_FALSE(one.diverged);
  }
  const BatchResult bounded = simulateInput(p, d, 1e3 * u, Disturbance{}, stream, 10.0);
  EXPECT_TRUE(bounded.diverged);
  EXPECT_EQ(bounded.divergedAt, simulate(p, d, 1e3 * u, {}, {stream}, 10.0).divergedAt);
  EXPECT_THROW(simulateInput(p, d, Eigen::RowVectorXd(), Disturbance{}, stream, kInf), std::invalid_argument);
}

}  // namespace
}  // namespace koopinv
