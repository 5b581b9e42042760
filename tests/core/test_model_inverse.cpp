// SPDX-License-Identifier: GPL-3.0-or-later
// Model-based inverses (model_inverse.h): the stable inverse tracks by simulation, equals the
// closed-form steady-state inverse of a sine, is linear and second-order accurate in the step,
// and pre-actuates; the causal inverse diverges at the rate of the right-half-plane zero and
// agrees with the stable one for a minimum-phase plant; the error paths.
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/model_inverse.h"
#include "core/simulation.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using testing::paperPlant;
using testing::transferFunction;

constexpr double kStep = 0.01;
constexpr Eigen::Index kSteps = 10000;  // 100 s

/// The plant's noise-free output for the input u (1 x (K+1)), foh, from the plant's x0.
Eigen::RowVectorXd simulatedOutput(const Plant& plant, const Eigen::RowVectorXd& u, double step) {
  const Eigen::MatrixXd inputs = u;
  BatchRequest request;
  request.inputs = &inputs;
  request.steps = inputs.cols() - 1;
  for (Eigen::Index k = 0; k < inputs.cols(); ++k) request.recordAt.push_back(k);
  request.divergenceBound = std::numeric_limits<double>::infinity();
  const BatchResult result = simulateBatch(plant, discretise(plant, step, Hold::foh), request);
  return result.clean.row(0);
}

/// max_k |y(k step) - y_d(k step)| when the plant is driven by u.
double trackingError(const Plant& plant, const Reference& reference,
                     const Eigen::RowVectorXd& u, double step) {
  const Eigen::RowVectorXd y = simulatedOutput(plant, u, step);
  const Eigen::RowVectorXd yd = referenceOnGrid(reference, step, 0, u.size() - 1, 0);
  return (y - yd).cwiseAbs().maxCoeff();
}

/// The steady-state inverse of a sine: a / |G(jw)| sin(w t + p - arg G(jw)) on the grid.
Eigen::RowVectorXd steadyStateInverse(const Plant& plant, const SineComponent& c, double step,
                                      Eigen::Index steps) {
  const std::complex<double> g = transferFunction(plant, {0.0, c.frequency});
  Eigen::RowVectorXd u(steps + 1);
  for (Eigen::Index k = 0; k <= steps; ++k)
    u(k) = c.amplitude / std::abs(g) *
           std::sin(c.frequency * static_cast<double>(k) * step + c.phase - std::arg(g));
  return u;
}

/// Coefficients (highest power first) of prod (s - root).
std::vector<double> polynomial(const std::vector<double>& roots) {
  std::vector<double> p{1.0};
  for (const double root : roots) {
    std::vector<double> q(p.size() + 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      q[i] += p[i];
      q[i + 1] -= root * p[i];
    }
    p = q;
  }
  return p;
}

std::vector<double> product(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> p(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) p[i + j] += a[i] * b[j];
  return p;
}

/// The log slope of |u| between grid indices i < j: the exponential rate of its growth.
double logSlope(const Eigen::RowVectorXd& u, Eigen::Index i, Eigen::Index j, double step) {
  return std::log(std::abs(u(j)) / std::abs(u(i))) / (static_cast<double>(j - i) * step);
}

/// The smooth step of the paper-plant tests: 0 until 40 s, 1 from 50 s.
Reference step40(int r) { return Reference::smoothStep(0.0, 1.0, 40.0, 50.0, r); }

// ---------------------------------------------------------------------------------------------
// The paper's plant, G(s) = (s - 1)(s + 2) / ((s + 0.5)(s + 1)(s^2 + 2s + 2)), r = 2.

TEST(StableInverse, PaperPlantSmoothStepTracksWithinAcceptanceBound) {
  const Plant plant = paperPlant();
  const Reference ref = step40(2);
  const Eigen::RowVectorXd u = stableInverseInput(plant, 2, ref, kStep, kSteps);
  ASSERT_EQ(u.size(), kSteps + 1);
  // The product's acceptance bound. Measured: 1.6e-6 (6.5e-6 at step 0.02: the foh
  // simulation of u and the linear hold of the forcing are both O(step^2)).
  EXPECT_LE(trackingError(plant, ref, u, kStep), 1e-5);
}

TEST(StableInverse, PaperPlantPreActuatesBoundedly) {
  const Plant plant = paperPlant();
  const Eigen::RowVectorXd u = stableInverseInput(plant, 2, step40(2), kStep, kSteps);
  ASSERT_TRUE(u.allFinite());
  // Bounded: a step of 1 in 10 s needs an input of order 1 (measured max |u| = 0.57).
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 5.0);
  // Non-causal: u acts before 40 s although y_d and all its derivatives are still 0 there.
  EXPECT_GT(std::abs(u(3900)), 1e-3);
  EXPECT_GT(std::abs(u(2000)), 1e-11);  // measured 2.4e-10 = 0.043 e^-19
  // Before 40 s the forcing vanishes, so u is the unstable mode alone, e^(1 (t - 40)) times a
  // constant: its log slope is the zero, 1, up to the round-off of 1000 products with e^-step
  // (measured 1.7e-14).
  EXPECT_NEAR(logSlope(u, 2000, 3000, kStep), 1.0, 1e-12);
  EXPECT_NEAR(logSlope(u, 3000, 3990, kStep), 1.0, 1e-12);
  // After 50 s y_d = 1: the stable mode e^(-2 (t - 50)) has died by 100 s and u is the dc
  // inverse 1 / G(0) = -0.5, up to round-off (measured 2e-14).
  EXPECT_NEAR(u(kSteps), 1.0 / transferFunction(plant, 0.0).real(), 1e-12);
}

TEST(StableInverse, PaperPlantSineEqualsSteadyStateInverse) {
  const Plant plant = paperPlant();
  // The paper's sin(0.1 t), and a faster sine where the step matters more.
  for (const SineComponent c : {SineComponent{1.0, 0.1, 0.0}, SineComponent{0.7, 2.0, 0.3}}) {
    const Reference ref = Reference::sine(c.amplitude, c.frequency, c.phase);
    const Eigen::RowVectorXd u = stableInverseInput(plant, 2, ref, kStep, kSteps);
    const Eigen::RowVectorXd exact = steadyStateInverse(plant, c, kStep, kSteps);
    // The linear hold of the forcing is O(step^2 w^2) relative to the input's size: measured
    // 1.8e-7 = 0.35 step^2 w^2 max|u| (w = 0.1) and 6.7e-5 = 0.07 step^2 w^2 max|u| (w = 2).
    const double bound = 0.5 * kStep * kStep * c.frequency * c.frequency * u.cwiseAbs().maxCoeff();
    EXPECT_LE((u - exact).cwiseAbs().maxCoeff(), bound) << "w = " << c.frequency;
  }
}

TEST(StableInverse, SecondOrderInTheStep) {
  // Halving the step divides the error of the linear hold by 4 (O(step^2), model_inverse.h).
  // Measured ratio 4.00002.
  const Plant plant = paperPlant();
  const SineComponent c{1.0, 2.0, 0.0};
  const Reference ref = Reference::sine(c.amplitude, c.frequency, c.phase);
  const double coarse = (stableInverseInput(plant, 2, ref, 0.04, 2500) -
                         steadyStateInverse(plant, c, 0.04, 2500)).cwiseAbs().maxCoeff();
  const double fine = (stableInverseInput(plant, 2, ref, 0.02, 5000) -
                       steadyStateInverse(plant, c, 0.02, 5000)).cwiseAbs().maxCoeff();
  EXPECT_NEAR(coarse / fine, 4.0, 0.2);
}

TEST(StableInverse, LinearInTheReference) {
  // The inverse of a sum of sines is the sum of the inverses (one multisine vs two sines).
  const Plant plant = paperPlant();
  const SineComponent a{1.0, 0.3, 0.2}, b{0.5, 1.7, -1.0};
  const Eigen::RowVectorXd both =
      stableInverseInput(plant, 2, Reference::multisine({a, b}), kStep, 2000);
  const Eigen::RowVectorXd sum =
      stableInverseInput(plant, 2, Reference::sine(a.amplitude, a.frequency, a.phase), kStep, 2000) +
      stableInverseInput(plant, 2, Reference::sine(b.amplitude, b.frequency, b.phase), kStep, 2000);
  // The same arithmetic in a different order: round-off of values of order 1.
  EXPECT_LE((both - sum).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StableInverse, TimeInvariant) {
  // Delaying the step by 5 s delays the input by 500 grid points.
  const Plant plant = paperPlant();
  const Eigen::RowVectorXd early =
      stableInverseInput(plant, 2, Reference::smoothStep(0.0, 1.0, 40.0, 50.0, 2), kStep, 8000);
  const Eigen::RowVectorXd late =
      stableInverseInput(plant, 2, Reference::smoothStep(0.0, 1.0, 45.0, 55.0, 2), kStep, 8500);
  // The step's polynomial is evaluated at shifted times: round-off of order-1 values, which
  // the unstable mode carries backward without growth.
  EXPECT_LE((late.tail(8001) - early).cwiseAbs().maxCoeff(), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The causal inverse.

TEST(CausalInverse, PaperPlantDivergesAtTheRateOfTheZero) {
  const Plant plant = paperPlant();
  const Eigen::RowVectorXd u =
      causalInverseInput(plant, 2, Reference::sine(1.0, 0.1, 0.0), kStep, kSteps);
  // |u| ~ c e^(1 t): from 60 s on, the sine (order 1) and the stable mode e^(-2t) are below
  // e^-60 relative, so the slope is the zero's real part, 1, to round-off (measured 7.5e-15).
  EXPECT_NEAR(logSlope(u, 6000, 10000, kStep), 1.0, 1e-12);
  EXPECT_GT(std::abs(u(kSteps)), 1e40);  // measured 7.6e42
  // The causal input starts where the state starts (eta(0) = 0), the stable one does not.
  const Eigen::RowVectorXd stable =
      stableInverseInput(plant, 2, Reference::sine(1.0, 0.1, 0.0), kStep, kSteps);
  EXPECT_GT(std::abs(u(0) - stable(0)), 1e-3);
}

TEST(CausalInverse, MayOverflowWithoutThrowing) {
  // e^(1 * 1000) overflows: the values become non-finite and the caller detects it.
  const Eigen::RowVectorXd u =
      causalInverseInput(paperPlant(), 2, Reference::sine(1.0, 0.1, 0.0), 0.1, 10000);
  EXPECT_FALSE(u.allFinite());
  EXPECT_TRUE(std::isfinite(u(0)));
}

TEST(CausalInverse, MinimumPhaseAgreesWithStableAndTracks) {
  // (s + 1) / ((s + 2)(s + 3)(s + 4)), r = 2, zero at -1.
  const Plant plant = plantFromTransferFunction({1.0, 1.0}, polynomial({-2.0, -3.0, -4.0}));
  const Reference ref = step40(2);
  const Eigen::RowVectorXd causal = causalInverseInput(plant, 2, ref, kStep, kSteps);
  const Eigen::RowVectorXd stable = stableInverseInput(plant, 2, ref, kStep, kSteps);
  // y_d = 0 before 40 s: both have eta = 0 there exactly, then the same recursion (the stable
  // one has no backward part): equal up to round-off of order-1 values (measured: equal).
  EXPECT_LE((causal - stable).cwiseAbs().maxCoeff(), 1e-12);
  // Measured 6.3e-7.
  EXPECT_LE(trackingError(plant, ref, causal, kStep), 1e-5);

  // For a sine the causal inverse starts from eta(0) = 0 and reaches the stable (steady-state)
  // one as e^(-t): after 40 s within e^-40 of amplitude-1 values (measured 3.6e-15; at t = 0
  // they differ by 1.4).
  const Reference sine = Reference::sine(1.0, 0.5, 0.0);
  const Eigen::RowVectorXd causalSine = causalInverseInput(plant, 2, sine, kStep, kSteps);
  const Eigen::RowVectorXd stableSine = stableInverseInput(plant, 2, sine, kStep, kSteps);
  EXPECT_GT(std::abs(causalSine(0) - stableSine(0)), 1e-2);
  EXPECT_LE((causalSine.tail(6001) - stableSine.tail(6001)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CausalInverse, StartsFromTheGivenInitialState) {
  // u(0) = (y_d^(r) - C A^r x(0)) / k with x(0) = P xi(0) + Z Z^T x0. For y_d = 0 (xi = 0)
  // and x0 in ker L (Z Z^T x0 = x0) that is -C A^r x0 / k.
  Plant plant = plantFromTransferFunction({1.0, 1.0}, polynomial({-2.0, -3.0, -4.0}));
  // ker [C; CA] for C = (1 1 0): x0 = (1, -1, 1) gives C x0 = 0 and C A x0 = x2 + x3 = 0.
  plant.x0 = Eigen::Vector3d(1.0, -1.0, 1.0);
  const Eigen::RowVectorXd u = causalInverseInput(plant, 2, Reference::sine(0.0, 1.0, 0.0), kStep, 100);
  const double k = plant.C * plant.A * plant.B;
  const double expected = -(plant.C * plant.A * plant.A * plant.x0)(0) / k;
  EXPECT_NEAR(u(0), expected, 1e-13);
  // The zero dynamics then decay as e^(-t): u(1 s) = e^-1 u(0).
  EXPECT_NEAR(u(100), std::exp(-1.0) * expected, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Other non-minimum-phase plants: orders, relative degrees and zero patterns.

struct InverseCase {
  const char* name;
  std::vector<double> numerator;
  std::vector<double> denominator;
  int r;
  double trackingBound;  ///< max |y - y_d| for the smooth step, with the measured value below
};

std::vector<InverseCase> inverseCases() {
  return {
      // (s - 2) / ((s + 1)(s + 3)), r = 1. Measured 1.5e-6.
      {"r1", {1.0, -2.0}, polynomial({-1.0, -3.0}), 1, 1e-5},
      // (s - 1) / ((s + 1)(s + 2)(s + 3)(s + 4)), r = 3. Measured 9.2e-7.
      {"r3", {1.0, -1.0}, polynomial({-1.0, -2.0, -3.0, -4.0}), 3, 1e-5},
      // Two right-half-plane zeros 1, 3 over five poles, r = 3. Measured 1.1e-6.
      {"two rhp zeros", polynomial({1.0, 3.0}), polynomial({-1.0, -2.0, -3.0, -4.0, -5.0}), 3,
       1e-5},
      // A complex pair 1 +/- 2j, r = 2. Measured 8.6e-7.
      {"complex rhp pair", {1.0, -2.0, 5.0}, polynomial({-1.0, -2.0, -3.0, -4.0}), 2, 1e-5},
      // Zeros 1, -3, -0.5 (both half planes) and complex poles -1 +/- 1j, r = 2. Measured 9.8e-7.
      {"mixed zeros", polynomial({1.0, -3.0, -0.5}),
       product({1.0, 2.0, 2.0}, polynomial({-2.0, -3.5, -4.0})), 2, 1e-5},
      // A double zero at 1 (a Jordan block of the zero dynamics), r = 2. Measured 1.2e-6.
      {"double rhp zero", polynomial({1.0, 1.0}), polynomial({-1.0, -2.0, -3.0, -4.0}), 2, 1e-5},
      // A triple zero at 1.5 next to a double zero at -1 (Jordan blocks of sizes 3 and 2; the
      // computed eigenvalues scatter by 1e-5, the sign function does not care), r = 1.
      // Measured 1.2e-6.
      {"triple rhp and double lhp zero", polynomial({1.5, 1.5, 1.5, -1.0, -1.0}),
       polynomial({-0.5, -2.0, -3.0, -4.0, -5.0, -6.0}), 1, 1e-5},
      // Five zeros spread over two decades on both sides, r = 2. Measured 1.6e-6.
      {"spread zeros", polynomial({30.0, 4.0, 0.5, -0.3, -20.0}),
       polynomial({-1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0}), 2, 1e-5},
  };
}

TEST(StableInverse, OtherPlantsTrackTheSmoothStep) {
  for (const InverseCase& c : inverseCases()) {
    const Plant plant = plantFromTransferFunction(c.numerator, c.denominator);
    ASSERT_EQ(analysePlant(plant).relativeDegree, c.r) << c.name;
    const Reference ref = step40(c.r);
    const Eigen::RowVectorXd u = stableInverseInput(plant, c.r, ref, kStep, kSteps);
    ASSERT_TRUE(u.allFinite()) << c.name;
    EXPECT_LE(trackingError(plant, ref, u, kStep), c.trackingBound) << c.name;
    // The causal input for the same reference is unbounded: every case has a zero with
    // Re z >= 1, so e^(Re z (100 - 40)) > 1e20 beyond the stable input (measured >= 2.7e24;
    // e^(30 t) overflows to a non-finite value).
    const Eigen::RowVectorXd causal = causalInverseInput(plant, c.r, ref, kStep, kSteps);
    const double last = std::abs(causal(kSteps));
    EXPECT_TRUE(!std::isfinite(last) || last > 1e20 * u.cwiseAbs().maxCoeff()) << c.name;
  }
}

TEST(StableInverse, OtherPlantsSineEqualsSteadyStateInverse) {
  const SineComponent s{1.0, 0.8, 0.4};
  const Reference ref = Reference::sine(s.amplitude, s.frequency, s.phase);
  for (const InverseCase& c : inverseCases()) {
    const Plant plant = plantFromTransferFunction(c.numerator, c.denominator);
    const Eigen::RowVectorXd u = stableInverseInput(plant, c.r, ref, kStep, 3000);
    const Eigen::RowVectorXd exact = steadyStateInverse(plant, s, kStep, 3000);
    // O(step^2 w^2) relative, as for the paper plant: measured constants 0.05-0.12.
    const double bound = 0.5 * kStep * kStep * s.frequency * s.frequency * exact.cwiseAbs().maxCoeff();
    EXPECT_LE((u - exact).cwiseAbs().maxCoeff(), bound) << c.name;
  }
}

TEST(StableInverse, AllZerosUnstable) {
  // (s - 1) / ((s + 1)(s + 2)), r = 1: the stable subspace is empty and only the backward
  // sweep acts. From 50 s on y_d = 1 is constant and the sweep starts at the equilibrium of
  // that forcing, so u is the dc inverse 1 / G(0) = -2 there (measured 1.4e-14 off).
  const Plant plant = plantFromTransferFunction({1.0, -1.0}, polynomial({-1.0, -2.0}));
  const Reference ref = step40(1);
  const Eigen::RowVectorXd u = stableInverseInput(plant, 1, ref, kStep, kSteps);
  EXPECT_NEAR(u.tail(5001).maxCoeff(), -2.0, 1e-12);
  EXPECT_NEAR(u.tail(5001).minCoeff(), -2.0, 1e-12);
  // Measured 1.5e-6.
  EXPECT_LE(trackingError(plant, ref, u, kStep), 1e-5);
}

TEST(StableInverse, SlowZeroAtTheCapStartsAtTheEquilibrium) {
  // (s - 0.001) / ((s + 1)(s + 2)), r = 1: 37 time constants of the zero would be 3.7e6 steps,
  // so the backward sweep is capped at 2e6 steps (20000 s, model_inverse.h) and its start
  // error would be e^-20 = 2e-9 relative. It starts at the equilibrium of the forcing, which is
  // exact here (y_d = 1 from 5 s on), so u = 1 / G(0) = -2000 from 5 s on, to round-off
  // amplified by the slow recursion's 1 / (1 - e^(-0.001 step)) = 1e5: 1e-11 relative
  // (measured 2.4e-12; a start at 0 instead would be off by 2e-9).
  const Plant plant = plantFromTransferFunction({1.0, -0.001}, polynomial({-1.0, -2.0}));
  const Eigen::RowVectorXd u =
      stableInverseInput(plant, 1, Reference::smoothStep(0.0, 1.0, 1.0, 5.0, 1), kStep, 1000);
  const double dc = 1.0 / transferFunction(plant, 0.0).real();
  EXPECT_LE((u.tail(501).array() - dc).abs().maxCoeff(), 1e-10 * std::abs(dc));
}

TEST(Inverses, NoInternalDynamicsIsTheDifferentialOperator) {
  // 1 / ((s + 1)(s + 2)), r = n = 2: u = y_d'' + 3 y_d' + 2 y_d, nothing to integrate.
  const Plant plant = plantFromTransferFunction({1.0}, polynomial({-1.0, -2.0}));
  const Reference ref = Reference::multisine({{1.0, 0.7, 0.1}, {0.3, 2.5, 1.0}});
  const Eigen::MatrixXd R = referenceOnGrid(ref, kStep, 0, 1000, 2);
  const Eigen::RowVectorXd expected = R.row(2) + 3.0 * R.row(1) + 2.0 * R.row(0);
  // The same terms through C A^r L^+: round-off of order-10 values.
  EXPECT_LE((stableInverseInput(plant, 2, ref, kStep, 1000) - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((causalInverseInput(plant, 2, ref, kStep, 1000) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Inverses, ZeroStepsGiveOneSample) {
  const Reference ref = Reference::sine(1.0, 0.1, 0.0);
  EXPECT_EQ(stableInverseInput(paperPlant(), 2, ref, kStep, 0).size(), 1);
  EXPECT_EQ(causalInverseInput(paperPlant(), 2, ref, kStep, 0).size(), 1);
}

// ---------------------------------------------------------------------------------------------
// Error paths.

/// Expects std::invalid_argument whose message contains `part`.
template <class F>
void expectInvalid(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing \"" << part << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Inverses, WrongRelativeDegreeThrows) {
  const Plant plant = paperPlant();
  const Reference ref = Reference::sine(1.0, 0.1, 0.0);
  for (const int r : {0, 1, 3, 4, 5, -1}) {
    const std::string message =
        "relativeDegree: expected 2 (the relative degree computed from the plant), got " +
        std::to_string(r);
    expectInvalid([&] { stableInverseInput(plant, r, ref, kStep, 10); }, message);
    expectInvalid([&] { causalInverseInput(plant, r, ref, kStep, 10); }, message);
  }
}

TEST(Inverses, BadGridThrows) {
  const Plant plant = paperPlant();
  const Reference ref = Reference::sine(1.0, 0.1, 0.0);
  for (const double step : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity()}) {
    expectInvalid([&] { stableInverseInput(plant, 2, ref, step, 10); }, "step: expected a positive");
    expectInvalid([&] { causalInverseInput(plant, 2, ref, step, 10); }, "step: expected a positive");
  }
  expectInvalid([&] { stableInverseInput(plant, 2, ref, kStep, -1); }, "steps: expected >= 0, got -1");
  expectInvalid([&] { causalInverseInput(plant, 2, ref, kStep, -1); }, "steps: expected >= 0, got -1");
}

TEST(StableInverse, ZeroOnTheImaginaryAxisThrows) {
  const Reference ref = Reference::sine(1.0, 0.1, 0.0);
  const std::vector<double> poles = polynomial({-1.0, -2.0, -3.0, -4.0});
  // Zeros +/- j (r = 2) and 0 (r = 3).
  const Plant oscillatory = plantFromTransferFunction({1.0, 0.0, 1.0}, poles);
  expectInvalid([&] { stableInverseInput(oscillatory, 2, ref, kStep, 10); },
                "stableInverseInput: expected no zero on the imaginary axis, got a zero at 0 - 1j");
  const Plant differentiator = plantFromTransferFunction({1.0, 0.0}, poles);
  expectInvalid([&] { stableInverseInput(differentiator, 3, ref, kStep, 10); },
                "expected no zero on the imaginary axis, got a zero at 0");
  // The causal inverse is defined for them (it merely does not decay).
  EXPECT_TRUE(causalInverseInput(oscillatory, 2, ref, kStep, 10).allFinite());
}

}  // namespace
}  // namespace koopinv
