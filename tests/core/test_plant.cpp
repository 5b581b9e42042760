// SPDX-License-Identifier: GPL-3.0-or-later
// Plant construction and analysis (plant.h): canonical form, poles, zeros, relative degree,
// gains, and the checks of Assumptions 2-3.
#include <algorithm>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/plant.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using Complex = std::complex<double>;

// Eigenvalues of well-separated, well-conditioned companion matrices are accurate to a few
// hundred eps; 1e-9 leaves room for the zero computation's SVD and projection.
constexpr double kRootTolerance = 1e-9;

void expectRoots(const std::vector<Complex>& actual, std::vector<Complex> expected) {
  ASSERT_EQ(actual.size(), expected.size());
  std::sort(expected.begin(), expected.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  // A conjugate pair has equal real parts up to round-off, so match each expected root to the
  // nearest actual one instead of relying on the order of the pair.
  for (const Complex& e : expected) {
    double best = 1e300;
    for (const Complex& a : actual) best = std::min(best, std::abs(a - e));
    EXPECT_LT(best, kRootTolerance) << "root " << e.real() << " + " << e.imag() << "j";
  }
}

Plant paperFromTransferFunction() {
  return plantFromTransferFunction({1.0, 1.0, -2.0}, {1.0, 3.5, 5.5, 4.0, 1.0});
}

TEST(Plant, CanonicalFormOfPaperTransferFunctionEqualsPaperMatrices) {
  const Plant p = paperFromTransferFunction();
  const Plant paper = testing::paperPlant();
  // Exact: the coefficients are copied (divided by the leading coefficient 1).
  EXPECT_EQ(p.A, paper.A);
  EXPECT_EQ(p.B, paper.B);
  EXPECT_EQ(p.C, paper.C);
  EXPECT_EQ(p.G, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(p.x0, Eigen::VectorXd::Zero(4));
}

TEST(Plant, CanonicalFormDividesByLeadingDenominatorCoefficient) {
  // 2 (s + 3) / (2 s^2 + 6 s + 4) = (s + 3) / (s^2 + 3 s + 2).
  const Plant p = plantFromTransferFunction({2.0, 6.0}, {2.0, 6.0, 4.0});
  Eigen::Matrix2d A;
  A << 0, 1, -2, -3;
  EXPECT_EQ(p.A, Eigen::MatrixXd(A));
  EXPECT_EQ(p.C, Eigen::RowVectorXd(Eigen::RowVector2d(3.0, 1.0)));
}

TEST(Plant, PaperPlantProperties) {
  const PlantProperties props = analysePlant(testing::paperPlant());
  expectRoots(props.poles, {{-1, 0}, {-1, 1}, {-1, -1}, {-0.5, 0}});
  expectRoots(props.zeros, {{1, 0}, {-2, 0}});
  EXPECT_EQ(props.relativeDegree, 2);
  // k = C A B and G(0) = (-1)(2) / (0.5 * 1 * 2): small integers, round-off only.
  EXPECT_NEAR(props.highFrequencyGain, 1.0, 1e-14);
  EXPECT_NEAR(props.dcGain, -2.0, 1e-12);
  // Poles sorted by real part, as documented.
  for (std::size_t i = 1; i < props.poles.size(); ++i)
    EXPECT_LE(props.poles[i - 1].real(), props.poles[i].real());
}

TEST(Plant, RelativeDegreeOneAndThree) {
  // r = 1: 3 (s - 1) / ((s + 1)(s + 2)) = (3 s - 3) / (s^2 + 3 s + 2), k = 3, dc = -1.5.
  const PlantProperties one = analysePlant(plantFromTransferFunction({3.0, -3.0}, {1.0, 3.0, 2.0}));
  EXPECT_EQ(one.relativeDegree, 1);
  EXPECT_NEAR(one.highFrequencyGain, 3.0, 1e-14);  // round-off of C B
  EXPECT_NEAR(one.dcGain, -1.5, 1e-12);              // round-off of an LU solve
  expectRoots(one.zeros, {{1, 0}});
  expectRoots(one.poles, {{-1, 0}, {-2, 0}});

  // r = 3: -0.5 (s - 2) / (s + 1)^4, k = -0.5, dc = 1.
  const PlantProperties three =
      analysePlant(plantFromTransferFunction({-0.5, 1.0}, {1.0, 4.0, 6.0, 4.0, 1.0}));
  EXPECT_EQ(three.relativeDegree, 3);
  EXPECT_NEAR(three.highFrequencyGain, -0.5, 1e-14);  // round-off of C A^2 B
  EXPECT_NEAR(three.dcGain, 1.0, 1e-12);
  expectRoots(three.zeros, {{2, 0}});
  // A fourfold pole is ill-conditioned: the computed roots scatter by about eps^(1/4) ~ 1e-4.
  ASSERT_EQ(three.poles.size(), 4u);
  for (const Complex& pole : three.poles) EXPECT_LT(std::abs(pole + 1.0), 1e-3);
}

TEST(Plant, NonCanonicalCoordinatesGiveSameProperties) {
  // A fixed, well-conditioned similarity transform (numbers chosen once, not random at run time).
  Eigen::Matrix4d T;
  T << 1.3, -0.4, 0.7, 0.2,
       0.5, 2.1, -0.3, 0.9,
       -0.8, 0.6, 1.7, -0.5,
       0.1, -1.2, 0.4, 1.9;
  const Plant paper = testing::paperPlant();
  const Eigen::Matrix4d Tinv = T.inverse();  // test-only, 4 x 4, condition number ~ 5
  Plant q = paper;
  q.A = T * paper.A * Tinv;
  q.B = T * paper.B;
  q.C = paper.C * Tinv;
  q.G = T * paper.G;
  const PlantProperties a = analysePlant(paper);
  const PlantProperties b = analysePlant(q);
  EXPECT_EQ(b.relativeDegree, a.relativeDegree);
  ASSERT_EQ(b.poles.size(), a.poles.size());
  ASSERT_EQ(b.zeros.size(), a.zeros.size());
  expectRoots(b.poles, a.poles);
  expectRoots(b.zeros, a.zeros);
  // Invariants of the transfer function, computed through T: round-off of the transform.
  EXPECT_NEAR(b.highFrequencyGain, a.highFrequencyGain, 1e-12);
  EXPECT_NEAR(b.dcGain, a.dcGain, 1e-12);
  // Not the paper's coordinates: the test would be vacuous if T had been the identity.
  EXPECT_GT((q.A - paper.A).norm(), 1.0);
}

TEST(Plant, NonStrictlyProperTransferFunctionsThrow) {
  EXPECT_THROW(plantFromTransferFunction({1.0, 2.0}, {1.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(plantFromTransferFunction({1.0, 0.0, 1.0}, {1.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(plantFromTransferFunction({0.0, 1.0}, {1.0, 3.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(plantFromTransferFunction({1.0}, {0.0, 1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(plantFromTransferFunction({}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(plantFromTransferFunction({1.0}, {1.0}), std::invalid_argument);
  EXPECT_NO_THROW(plantFromTransferFunction({1.0}, {1.0, 2.0}));
}

TEST(Plant, ZeroTransferFunctionThrows) {
  Plant p = testing::paperPlant();
  p.C.setZero();
  EXPECT_THROW(analysePlant(p), std::invalid_argument);
}

TEST(Plant, PaperPlantPassesAssumptions) {
  const AssumptionCheck check = checkAssumptions(analysePlant(testing::paperPlant()), 2);
  EXPECT_TRUE(check.errors.empty());
  EXPECT_TRUE(check.warnings.empty());
}

TEST(Plant, MismatchedRelativeDegreeIsAnError) {
  const AssumptionCheck check = checkAssumptions(analysePlant(testing::paperPlant()), 3);
  ASSERT_EQ(check.errors.size(), 1u);
  EXPECT_NE(check.errors[0].find("expected 2"), std::string::npos) << check.errors[0];
  EXPECT_NE(check.errors[0].find("got 3"), std::string::npos) << check.errors[0];
}

TEST(Plant, UnstablePoleIsAnError) {
  // (s - 1) / ((s - 0.5)(s + 2)) = (s - 1) / (s^2 + 1.5 s - 1).
  const AssumptionCheck check =
      checkAssumptions(analysePlant(plantFromTransferFunction({1.0, -1.0}, {1.0, 1.5, -1.0})), 1);
  ASSERT_EQ(check.errors.size(), 1u);
  EXPECT_NE(check.errors[0].find("pole"), std::string::npos) << check.errors[0];
  EXPECT_NE(check.errors[0].find("0.5"), std::string::npos) << check.errors[0];
}

TEST(Plant, PoleOnImaginaryAxisIsAnError) {
  // (s - 1) / (s (s + 1)): a pole at 0 is not in the open left half plane.
  const AssumptionCheck check =
      checkAssumptions(analysePlant(plantFromTransferFunction({1.0, -1.0}, {1.0, 1.0, 0.0})), 1);
  ASSERT_EQ(check.errors.size(), 1u);
  EXPECT_NE(check.errors[0].find("pole"), std::string::npos) << check.errors[0];
}

TEST(Plant, ZeroOnImaginaryAxisIsAnError) {
  // (s^2 + 1)(s - 1) / (s + 1)^5: zeros at +-j and 1 (also non-minimum phase).
  const std::vector<double> num = {1.0, -1.0, 1.0, -1.0};
  const std::vector<double> den = {1.0, 5.0, 10.0, 10.0, 5.0, 1.0};
  const PlantProperties props = analysePlant(plantFromTransferFunction(num, den));
  expectRoots(props.zeros, {{1, 0}, {0, 1}, {0, -1}});
  // Default tolerance 1e-9: the simple zeros at +-j are computed to round-off (~1e-15).
  const AssumptionCheck check = checkAssumptions(props, 2);
  ASSERT_EQ(check.errors.size(), 2u);  // one message per zero on the axis
  for (const std::string& e : check.errors)
    EXPECT_NE(e.find("zero on the imaginary axis"), std::string::npos) << e;
  EXPECT_TRUE(check.warnings.empty());
}

TEST(Plant, MinimumPhaseIsOnlyAWarning) {
  // (s + 1) / ((s + 2)(s + 3)): all zeros in the left half plane.
  const AssumptionCheck check =
      checkAssumptions(analysePlant(plantFromTransferFunction({1.0, 1.0}, {1.0, 5.0, 6.0})), 1);
  EXPECT_TRUE(check.errors.empty());
  ASSERT_EQ(check.warnings.size(), 1u);
  EXPECT_NE(check.warnings[0].find("minimum phase"), std::string::npos) << check.warnings[0];
}

}  // namespace
}  // namespace koopinv
