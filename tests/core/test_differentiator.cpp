// SPDX-License-Identifier: GPL-3.0-or-later
// The Savitzky-Golay differentiator (differentiator.h): exact for polynomials up to its degree,
// the classical weights, held ends, and a smooth trajectory's derivatives to the accuracy its
// window allows.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/differentiator.h"
#include "core/reference.h"

namespace koopinv {
namespace {

TEST(SavitzkyGolay, FiveSampleQuadraticWeightsAreTheClassicalOnes) {
  // Savitzky and Golay (1964), quadratic over 5 samples: smoothing (-3, 12, 17, 12, -3) / 35,
  // first derivative (-2, -1, 0, 1, 2) / 10.
  const std::vector<double> smooth = savitzkyGolayWeights(0, 2, 2), slope = savitzkyGolayWeights(1, 2, 2);
  const double expectedSmooth[] = {-3, 12, 17, 12, -3}, expectedSlope[] = {-2, -1, 0, 1, 2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(smooth[static_cast<std::size_t>(i)], expectedSmooth[i] / 35.0, 1e-14);  // rationals up to round-off
    EXPECT_NEAR(slope[static_cast<std::size_t>(i)], expectedSlope[i] / 10.0, 1e-14);
  }
}

TEST(SavitzkyGolay, ExactForPolynomialsOfItsDegree) {
  // y = 1 - 2 t + 3 t^2 - t^3 + 0.5 t^4 on a grid of 0.1: degree 4 over 13 samples differentiates
  // it exactly away from the ends (round-off of the least-squares weights: 1e-9 relative).
  const double h = 0.1;
  Eigen::RowVectorXd y(60);
  for (Eigen::Index k = 0; k < y.size(); ++k) {
    const double t = h * static_cast<double>(k);
    y(k) = 1 - 2 * t + 3 * t * t - t * t * t + 0.5 * t * t * t * t;
  }
  const Eigen::MatrixXd d = smoothedDerivatives(y, h, 2, 4, 6);
  for (Eigen::Index k = 6; k < 54; ++k) {
    const double t = h * static_cast<double>(k);
    EXPECT_NEAR(d(1, k), -2 + 6 * t - 3 * t * t + 2 * t * t * t, 1e-9 * (1 + std::abs(d(1, k)))) << t;
    EXPECT_NEAR(d(2, k), 6 - 6 * t + 6 * t * t, 1e-8 * (1 + std::abs(d(2, k)))) << t;
  }
  EXPECT_EQ(d.row(0), y);
}

TEST(SavitzkyGolay, HeldEndsGiveZeroDerivativesOfAConstant) {
  const Eigen::MatrixXd d = smoothedDerivatives(Eigen::RowVectorXd::Constant(20, 3.0), 0.01, 2, 4, 6);
  EXPECT_LT(d.bottomRows(2).cwiseAbs().maxCoeff(), 1e-9);  // sums of weights: round-off of 1/h^2
}

TEST(SavitzkyGolay, SmoothStepDerivativesToTheWindowsAccuracy) {
  // A smooth step over 5 s sampled every 0.01 s: the window (0.12 s) is short against the
  // step, so the estimate is within 2e-4 of the largest exact derivative (measured 1.0e-4 for
  // the second: the window sees the step's terms of degree 5 to 7 that a quartic cannot follow).
  const Reference step = Reference::smoothStep(0, 1, 5, 10, 2);
  const Eigen::MatrixXd exact = referenceOnGrid(step, 0.01, 0, 1500, 2);
  const Eigen::MatrixXd estimated = smoothedDerivatives(exact.row(0), 0.01, 2, 4, 6);
  for (int order = 1; order <= 2; ++order)
    EXPECT_LT((estimated.row(order) - exact.row(order)).cwiseAbs().maxCoeff(), 2e-4 * exact.row(order).cwiseAbs().maxCoeff()) << order;
}

TEST(SavitzkyGolay, RejectsAWindowTooShortForItsDegree) {
  EXPECT_THROW(savitzkyGolayWeights(1, 5, 2), std::invalid_argument);  // 5 samples cannot fit degree 5
  EXPECT_THROW(savitzkyGolayWeights(3, 2, 4), std::invalid_argument);
}

}  // namespace
}  // namespace koopinv
