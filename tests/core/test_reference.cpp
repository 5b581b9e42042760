// SPDX-License-Identifier: GPL-3.0-or-later
// Desired outputs and their exact derivatives (reference.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/reference.h"

namespace koopinv {
namespace {

constexpr double kPi = std::numbers::pi;

/// Fourth-order central difference of y_d^(order) (a cross-check only; the product never
/// differentiates numerically). Truncation error h^4/30 max|y^(order+5)|, round-off ~ eps |y| / h.
double centralDifference(const Reference& ref, double t, int order, double h) {
  return (referenceValue(ref, t - 2 * h, order) - 8 * referenceValue(ref, t - h, order) +
          8 * referenceValue(ref, t + h, order) - referenceValue(ref, t + 2 * h, order)) /
         (12 * h);
}

Reference threeSines() {
  return Reference::multisine({{1.0, 0.1, 0.0}, {0.3, 0.7, 0.4}, {-0.2, 2.5, -1.1}});
}

TEST(Reference, SineDerivativesMatchClosedForm) {
  const double a = 1.7, w = 0.9, p = 0.3;
  const Reference ref = Reference::sine(a, w, p);
  for (double t : {-3.0, 0.0, 0.37, 12.5, 99.99}) {
    for (int i = 0; i <= 6; ++i) {
      const double expected = a * std::pow(w, i) * std::sin(w * t + p + i * kPi / 2);
      // The closed form rounds its longer argument w t + p + i pi/2 differently: a few eps
      // of the argument (|arg| < 100) times the amplitude a w^i.
      EXPECT_NEAR(referenceValue(ref, t, i), expected, 1e-13 * a * std::pow(w, i) * (1 + std::abs(t)))
          << "t = " << t << ", order " << i;
    }
  }
}

TEST(Reference, MultisineIsSumOfComponents) {
  const Reference ref = threeSines();
  for (double t : {-1.0, 0.0, 2.2, 40.0}) {
    for (int i = 0; i <= 4; ++i) {
      double expected = 0.0;
      double scale = 0.0;
      for (const SineComponent& c : ref.components) {
        expected += c.amplitude * std::pow(c.frequency, i) *
                    std::sin(c.frequency * t + c.phase + i * kPi / 2);
        scale += std::abs(c.amplitude) * std::pow(c.frequency, i);
      }
      // As above: argument rounding, a few eps of |arg| times the summed amplitudes.
      EXPECT_NEAR(referenceValue(ref, t, i), expected, 1e-13 * scale * (1 + std::abs(t)));
    }
  }
}

TEST(Reference, DerivativesAgreeWithFiniteDifferences) {
  const Reference smooth = Reference::smoothStep(-0.5, 2.0, 1.0, 4.0, 2);
  for (const Reference& ref : {Reference::sine(1.0, 0.8, 0.2), threeSines(), smooth}) {
    for (double t : {1.3, 2.0, 2.9, 3.6}) {  // inside the smooth-step's ramp
      for (int i = 1; i <= 4; ++i) {
        // h = 1e-3: truncation <= 1e-12/30 max|y^(i+5)| (< 1e-10 here), round-off
        // ~ 1e-16 |y^(i-1)| / 1e-3 < 1e-11: 1e-8 is safely above both and far below |y^(i)|.
        EXPECT_NEAR(referenceValue(ref, t, i), centralDifference(ref, t, i - 1, 1e-3), 1e-8)
            << referenceKindName(ref.kind) << " t = " << t << ", order " << i;
      }
    }
  }
}

TEST(Reference, SmoothnessIsMaxOfThreeAndRelativeDegree) {
  EXPECT_EQ(Reference::smoothStep(0, 1, 0, 1, 1).smoothness, 3);
  EXPECT_EQ(Reference::smoothStep(0, 1, 0, 1, 3).smoothness, 3);
  EXPECT_EQ(Reference::smoothStep(0, 1, 0, 1, 5).smoothness, 5);
  EXPECT_THROW(Reference::smoothStep(0, 1, 2, 2, 2), std::invalid_argument);
  EXPECT_THROW(Reference::smoothStep(0, 1, 3, 2, 2), std::invalid_argument);
}

TEST(Reference, SmoothStepIsConstantOutsideRamp) {
  const Reference ref = Reference::smoothStep(-0.5, 2.0, 1.0, 4.0, 2);
  for (double t : {-10.0, 0.0, 1.0}) {
    EXPECT_EQ(referenceValue(ref, t, 0), -0.5);
    for (int i = 1; i <= 5; ++i) EXPECT_EQ(referenceValue(ref, t, i), 0.0);
  }
  for (double t : {4.0, 4.5, 100.0}) {
    EXPECT_EQ(referenceValue(ref, t, 0), 2.0);
    for (int i = 1; i <= 5; ++i) EXPECT_EQ(referenceValue(ref, t, i), 0.0);
  }
}

TEST(Reference, SmoothStepDerivativesVanishToOrderQAtBothEnds) {
  for (int r : {2, 5}) {
    const double from = 1.0, to = -2.0, start = 2.0, end = 5.0, L = end - start;
    const Reference ref = Reference::smoothStep(from, to, start, end, r);
    const int q = std::max(3, r);
    ASSERT_EQ(ref.smoothness, q);
    // Next to the start, y^(i) minus its value outside behaves like delta^(q+1-i): the measured
    // exponent log2(f(delta) / f(delta / 2)) must be q + 1 - i. The next term of the expansion
    // moves it by a few hundredths at delta = 2e-3 L; one order less vanishing would move it
    // by 1, so 0.1 separates the two.
    const double delta = 2e-3 * L;
    for (int i = 0; i <= q; ++i) {
      const double offset = i == 0 ? from : 0.0;
      const double exponent = std::log2((referenceValue(ref, start + delta, i) - offset) /
                                        (referenceValue(ref, start + delta / 2, i) - offset));
      EXPECT_NEAR(exponent, q + 1 - i, 0.1) << "q " << q << ", order " << i;
      // The end mirrors the start, s(1 - tau) = 1 - s(tau), i.e.
      // y^(i)(end - d) - offset = (-1)^(i+1) (y^(i)(start + d) - offset'). Near tau = 1 the
      // power-basis Horner sum cancels terms of size ~ max|coefficient| (q + 1)^i ~ 1e4 (q+1)^i,
      // so the mirror holds to about 1e-16 times that (before the 1 / L^i scaling).
      for (double d : {delta, delta / 2}) {
        const double mirrored = (i % 2 ? 1.0 : -1.0) * (referenceValue(ref, start + d, i) - offset);
        const double roundOff = 1e-12 * std::pow(q + 1.0, i) / std::pow(L, i) * std::abs(to - from);
        EXPECT_NEAR(referenceValue(ref, end - d, i) - (i == 0 ? to : 0.0), mirrored, roundOff)
            << "end, q " << q << ", order " << i;
      }
    }
    // Derivative q + 1 does not vanish: s(tau) ~ binom(2q+1, q) tau^(q+1) at 0, so it tends to
    // (to - from) binom(2q+1, q) (q+1)! / L^(q+1). At delta = 1e-6 L the next term is ~1e-5
    // relative, so 1e-4 relative.
    double factorial = 1.0, binomial = 1.0;
    for (int k = 2; k <= q + 1; ++k) factorial *= k;
    for (int k = 1; k <= q; ++k) binomial = binomial * (q + 1 + k) / k;
    const double limit = (to - from) * binomial * factorial / std::pow(L, q + 1);
    EXPECT_NEAR(referenceValue(ref, start + 1e-6 * L, q + 1), limit, 1e-4 * std::abs(limit));
  }
}

TEST(Reference, SmoothStepIsMonotoneAndSymmetric) {
  const double from = 0.5, to = 3.0, start = -1.0, end = 7.0, mid = 0.5 * (start + end);
  const Reference ref = Reference::smoothStep(from, to, start, end, 4);
  double previous = referenceValue(ref, start, 0);
  for (int k = 1; k <= 1000; ++k) {
    const double t = start + (end - start) * k / 1000.0;
    const double value = referenceValue(ref, t, 0);
    EXPECT_GE(value, previous) << "t = " << t;
    if (k < 1000) {
      EXPECT_GT(referenceValue(ref, t, 1), 0.0) << "t = " << t;
    }
    previous = value;
  }
  // s(tau) + s(1 - tau) = 1: point symmetry about (mid, (from + to) / 2). Round-off of a
  // degree-9 Horner evaluation with coefficients up to ~1e3: 1e-12 of the step height.
  for (double d : {0.0, 0.1, 1.3, 2.9, 3.99}) {
    EXPECT_NEAR(referenceValue(ref, mid + d, 0) + referenceValue(ref, mid - d, 0), from + to,
                1e-12 * (to - from));
    // Odd derivative orders are even about the midpoint, even orders odd.
    EXPECT_NEAR(referenceValue(ref, mid + d, 1), referenceValue(ref, mid - d, 1), 1e-12);
    EXPECT_NEAR(referenceValue(ref, mid + d, 2), -referenceValue(ref, mid - d, 2), 1e-12);
  }
}

TEST(Reference, GridEqualsPointwiseValuesBitForBit) {
  const double step = 0.01;
  for (const Reference& ref :
       {Reference::sine(1.0, 0.1, 0.0), threeSines(), Reference::smoothStep(0, 1, -0.3, 0.4, 4)}) {
    const Eigen::Index first = -57, last = 123;
    const int maxOrder = 5;
    const Eigen::MatrixXd grid = referenceOnGrid(ref, step, first, last, maxOrder);
    ASSERT_EQ(grid.rows(), maxOrder + 1);
    ASSERT_EQ(grid.cols(), last - first + 1);
    for (Eigen::Index k = first; k <= last; ++k)
      for (int i = 0; i <= maxOrder; ++i)
        ASSERT_EQ(grid(i, k - first), referenceValue(ref, static_cast<double>(k) * step, i))
            << referenceKindName(ref.kind) << " k = " << k << ", order " << i;
  }
}

TEST(Reference, GridRejectsEmptyRange) {
  EXPECT_THROW(referenceOnGrid(Reference::sine(1, 1, 0), 0.1, 5, 4, 0), std::invalid_argument);
  EXPECT_THROW(referenceOnGrid(Reference::sine(1, 1, 0), 0.1, 0, 4, -1), std::invalid_argument);
}

TEST(Reference, KindNames) {
  EXPECT_EQ(referenceKindName(ReferenceKind::sine), "sine");
  EXPECT_EQ(referenceKindName(ReferenceKind::multisine), "multisine");
  EXPECT_EQ(referenceKindName(ReferenceKind::smooth_step), "smooth-step");
}

}  // namespace
}  // namespace koopinv

namespace koopinv {
namespace {

TEST(SchroederMultisine, TonesSpanTheBandWithSchroedersPhases) {
  const Reference r = Reference::schroederMultisine(0.02, 6.0, 120, 0.1);
  ASSERT_EQ(r.components.size(), 120u);
  EXPECT_EQ(r.components.front().frequency, 0.02);
  EXPECT_NEAR(r.components.back().frequency, 6.0, 1e-15);  // w_min + 119 (w_max - w_min)/119
  const double pi = 3.14159265358979323846;
  for (int k = 1; k <= 120; ++k) {
    const SineComponent& c = r.components[static_cast<std::size_t>(k - 1)];
    EXPECT_EQ(c.amplitude, 0.1);
    EXPECT_NEAR(c.frequency, 0.02 + (k - 1) * 5.98 / 119, 1e-14);
    // Reduced to (-pi, pi], equal to -pi k (k - 1) / 120 mod 2 pi (within round-off of ~400).
    EXPECT_LE(std::abs(c.phase), pi + 1e-12);
    EXPECT_NEAR(std::remainder(c.phase + pi * k * (k - 1.0) / 120, 2 * pi), 0.0, 1e-12) << k;
  }
  EXPECT_EQ(referenceValue(r, 3.7, 1), referenceValue(Reference::multisine(r.components), 3.7, 1));
}

TEST(SchroederMultisine, CrestFactorIsLowerThanWithZeroPhases) {
  // Schroeder's phases spread the tones' peaks: the crest factor (peak / rms) of 120 tones stays
  // near 2, while zero phases pile every tone up at t = 0 (crest sqrt(2 * 120) ~ 15.5).
  const Reference schroeder = Reference::schroederMultisine(0.02, 6.0, 120, 1.0);
  Reference aligned = schroeder;
  for (SineComponent& c : aligned.components) c.phase = 0.5 * 3.14159265358979323846;  // cosines
  const auto crest = [](const Reference& r) {
    const Eigen::RowVectorXd y = referenceOnGrid(r, 0.01, 0, 31400, 0);  // one period of 0.02 rad/s
    return y.cwiseAbs().maxCoeff() / std::sqrt(y.squaredNorm() / static_cast<double>(y.size()));
  };
  EXPECT_LT(crest(schroeder), 3.0);
  EXPECT_GT(crest(aligned), 10.0);
}

TEST(SchroederMultisine, RejectsAnEmptyBand) {
  EXPECT_THROW(Reference::schroederMultisine(1.0, 1.0, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(Reference::schroederMultisine(-1.0, 1.0, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(Reference::schroederMultisine(0.0, 1.0, 0, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(Reference::schroederMultisine(1.0, 1.0, 1, 1.0));
}

}  // namespace
}  // namespace koopinv
