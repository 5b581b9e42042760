// SPDX-License-Identifier: GPL-3.0-or-later
// The Koopman-type operator (koopman_operator.h): the basis Phi on the grid, Definition 1
// (Eq. (8)), with its rows in the advance-first order, and the input u = <K, Phi> of Eq. (9).
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/koopman_operator.h"
#include "core/reference.h"
#include "fixed_matrix.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using testing::fixedMatrix;
using testing::sameBits;

/// Two tones with phases: no symmetry in time, so an advance is not mistaken for a delay.
Reference twoTones() { return Reference::multisine({{1.0, 0.7, 0.2}, {0.5, 3.0, -1.0}}); }

TEST(Operator, BasisRowsAreShiftsThenDerivatives) {
  const OperatorShape shape{3, 0.05, 2};
  const double step = 0.01;
  const Eigen::Index s = 5, K = 120;
  for (const Reference& ref :
       {Reference::sine(1.0, 0.1, 0.0), Reference::multisine({{1.0, 0.7, 0.2}, {0.5, 3.0, -1.0}})}) {
    const Eigen::MatrixXd basis = basisOnGrid(ref, shape, step, s, K);
    ASSERT_EQ(basis.rows(), 2 * 3 + 2);
    ASSERT_EQ(basis.cols(), K + 1);
    for (Eigen::Index k = 0; k <= K; ++k) {
      // Row i < 2N: y_d(t_k - d dt) with d = i - N + 1 = -2, ..., 3 (row 0: the largest advance).
      for (int i = 0; i < 2 * shape.N; ++i) {
        const int d = shape.shiftOf(i);
        EXPECT_EQ(d, i - 2);
        // Bit for bit: both evaluate y_d at the grid time (k - d s) step.
        ASSERT_EQ(basis(i, k), referenceValue(ref, static_cast<double>(k - d * s) * step, 0))
            << "row " << i << ", k " << k;
      }
      // Rows 2N, 2N + 1: the first and second derivative at t_k.
      ASSERT_EQ(basis(6, k), referenceValue(ref, static_cast<double>(k) * step, 1)) << "k " << k;
      ASSERT_EQ(basis(7, k), referenceValue(ref, static_cast<double>(k) * step, 2)) << "k " << k;
    }
  }
  EXPECT_THROW(basisOnGrid(Reference::sine(1, 1, 0), shape, step, 0, K), std::invalid_argument);
  EXPECT_THROW(basisOnGrid(Reference::sine(1, 1, 0), OperatorShape{0, 0.05, 2}, step, s, K),
               std::invalid_argument);
}

TEST(Operator, InputIsInnerProductWithBasis) {
  const Eigen::MatrixXd basis = fixedMatrix(5, 30, 11);
  const Eigen::VectorXd K = fixedMatrix(5, 1, 12);
  const Eigen::RowVectorXd u = operatorInput(K, basis);
  ASSERT_EQ(u.size(), 30);
  for (Eigen::Index k = 0; k < 30; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < 5; ++i) sum += K(i) * basis(i, k);
    EXPECT_NEAR(u(k), sum, 1e-15);  // summation order may differ: a few ulps of terms <= 1
  }
  EXPECT_THROW(operatorInput(Eigen::VectorXd::Ones(4), basis), std::invalid_argument);
}

TEST(Operator, BasisOnAWindowEqualsTheFullGridWhereTheyOverlap) {
  // The values at a grid point do not depend on first and last: every window k = first..last
  // is, column for column, the part of a wider window that it overlaps, and on k >= 0 the
  // columns of the k = 0..last call. Bit for bit: each entry is y_d (or a derivative) at the
  // same grid index, whichever window asks for it.
  const OperatorShape shape{4, 0.03, 2};
  const double step = 0.01;
  const Eigen::Index s = 3, last = 200;
  for (const Reference& ref : {twoTones(), Reference::smoothStep(-1.0, 2.0, -0.5, 0.8, 2)}) {
    const Eigen::MatrixXd full = basisOnGrid(ref, shape, step, s, last);
    ASSERT_EQ(full.rows(), shape.size());
    ASSERT_EQ(full.cols(), last + 1);
    EXPECT_TRUE(sameBits(basisOnGrid(ref, shape, step, s, 0, last), full));

    const Eigen::Index lo = -150, hi = 260;  // the preview before t = 0 and past the horizon
    const Eigen::MatrixXd wide = basisOnGrid(ref, shape, step, s, lo, hi);
    ASSERT_EQ(wide.cols(), hi - lo + 1);
    EXPECT_TRUE(sameBits(wide.middleCols(-lo, last + 1), full));
    const std::vector<std::pair<Eigen::Index, Eigen::Index>> windows{
        {0, 0}, {lo, lo}, {-37, 12}, {13, 13}, {13, last}, {150, hi}, {-1, 0}};
    for (const auto& [first, end] : windows) {
      const Eigen::MatrixXd window = basisOnGrid(ref, shape, step, s, first, end);
      ASSERT_EQ(window.rows(), shape.size());
      ASSERT_EQ(window.cols(), end - first + 1);
      EXPECT_TRUE(sameBits(window, wide.middleCols(first - lo, end - first + 1))) << "k = " << first << ".." << end;
    }
  }
  EXPECT_THROW(basisOnGrid(twoTones(), shape, step, s, 5, 4), std::invalid_argument);
}

TEST(Operator, ShiftRowIIsTheReferenceAtTkMinusDiDt) {
  // Row i < 2N of the basis at t_k is y_d(t_k - d_i dt) with d_i = i - N + 1: row 0 is the
  // largest advance y_d(t_k + (N - 1) dt), row N - 1 the reference itself and row 2N - 1 the
  // largest delay y_d(t_k - N dt). Checked on a window with negative grid indices (the preview
  // before t = 0), with dt = 5 steps and the time t_k - d_i dt computed from dt itself.
  const OperatorShape shape{4, 0.05, 1};
  const double step = 0.01;
  const Eigen::Index s = 5, first = -80, last = 120;
  for (const Reference& ref : {twoTones(), Reference::smoothStep(-1.0, 2.0, -0.5, 0.8, 1)}) {
    const Eigen::MatrixXd basis = basisOnGrid(ref, shape, step, s, first, last);
    ASSERT_EQ(basis.rows(), 2 * 4 + 1);
    ASSERT_EQ(basis.cols(), last - first + 1);
    for (Eigen::Index k = first; k <= last; ++k) {
      const Eigen::Index column = k - first;
      const double t = static_cast<double>(k) * step;
      for (int i = 0; i < 2 * shape.N; ++i) {
        const int d = i - shape.N + 1;
        // t_k - d dt and the grid time (k - d s) h differ by the rounding of the times (|t| <
        // 1.5: ~1e-15 s), times |y_d'| < 6: under 1e-14. 1e-12 is far below the change of y_d
        // over one step (~1e-2), so a row off by a step, or by a sign, fails.
        ASSERT_NEAR(basis(i, column), referenceValue(ref, t - d * shape.dt, 0), 1e-12) << "row " << i << ", k " << k;
      }
      // The order, bit for bit (the same grid samples): row 0 is the largest advance, row N - 1
      // the reference at t_k, row 2N - 1 the largest delay.
      ASSERT_EQ(basis(0, column), referenceValue(ref, static_cast<double>(k + (shape.N - 1) * s) * step, 0)) << "k " << k;
      ASSERT_EQ(basis(shape.N - 1, column), referenceValue(ref, t, 0)) << "k " << k;
      ASSERT_EQ(basis(2 * shape.N - 1, column), referenceValue(ref, static_cast<double>(k - shape.N * s) * step, 0)) << "k " << k;
      // Each shift row is the one above it delayed by dt: row i + 1 at t_k + dt is row i at t_k.
      if (k + s <= last) {
        for (int i = 0; i + 1 < 2 * shape.N; ++i) ASSERT_EQ(basis(i + 1, column + s), basis(i, column)) << "row " << i << ", k " << k;
      }
    }
  }
}

TEST(Operator, InputIsLinearInK) {
  // Eq. (9) is an inner product, so u is linear in K: u(a K1 + b K2) = a u(K1) + b u(K2),
  // u(0) = 0, and the unit vector e_i gives back row i of the basis.
  const OperatorShape shape{3, 0.02, 2};
  const Eigen::MatrixXd basis = basisOnGrid(twoTones(), shape, 0.01, 2, -20, 150);
  const Eigen::VectorXd K1 = fixedMatrix(shape.size(), 1, 51), K2 = fixedMatrix(shape.size(), 1, 52);
  const double a = 1.75, b = -0.625;
  const Eigen::VectorXd combination = a * K1 + b * K2;
  const Eigen::RowVectorXd u = operatorInput(combination, basis);
  const Eigen::RowVectorXd superposed = a * operatorInput(K1, basis) + b * operatorInput(K2, basis);
  ASSERT_EQ(u.size(), basis.cols());
  // 8 products of |K| < 2.4 and |phi| < 5 (the second derivative of the two tones): round-off
  // of sums below ~100 is a few 1e-14; 1e-12 is far below |u| (~1).
  EXPECT_LT((u - superposed).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(u.cwiseAbs().maxCoeff(), 0.1);  // the check above is not 0 = 0
  EXPECT_EQ(operatorInput(Eigen::VectorXd::Zero(shape.size()), basis).cwiseAbs().maxCoeff(), 0.0);
  for (Eigen::Index i = 0; i < shape.size(); ++i) {
    // Exact: one product with 1 and sums of zeros.
    EXPECT_TRUE(sameBits(operatorInput(Eigen::VectorXd::Unit(shape.size(), i), basis), basis.row(i))) << "e_" << i;
  }
}

TEST(Operator, BasisOnSamplesIsTheBasisOfTheSampledReferenceHeldBeyondItsEnds) {
  const OperatorShape shape{3, 0.05, 2};
  const double step = 0.01;
  const Eigen::Index s = 5, n = 200;
  const Reference ref = twoTones();
  const Eigen::MatrixXd samples = referenceOnGrid(ref, step, 0, n - 1, shape.r);  // y_d, y_d', y_d''
  const Eigen::MatrixXd sampled = basisOnSamples(samples, shape, s, -30, n + 40);
  ASSERT_EQ(sampled.rows(), shape.size());
  ASSERT_EQ(sampled.cols(), n + 40 + 30 + 1);
  // Where every shifted sample lies inside the samples, it is the basis of the reference itself,
  // bit for bit: the same values of y_d at the same grid times.
  const Eigen::Index first = shape.N * s, last = n - 1 - (shape.N - 1) * s;  // d = N .. -N + 1
  const Eigen::MatrixXd exact = basisOnGrid(ref, shape, step, s, first, last);
  EXPECT_TRUE(sameBits(sampled.middleCols(first + 30, last - first + 1), exact));
  // Beyond the ends, y_d is held at its first and last samples and its derivatives are zero.
  for (Eigen::Index k = -30; k <= n + 40; ++k) {
    for (int i = 0; i < 2 * shape.N; ++i) {
      const Eigen::Index at = k - shape.shiftOf(i) * s;
      const double expected = at < 0 ? samples(0, 0) : at >= n ? samples(0, n - 1) : samples(0, at);
      ASSERT_EQ(sampled(i, k + 30), expected) << "row " << i << ", k = " << k;
    }
    for (int order = 1; order <= shape.r; ++order)
      ASSERT_EQ(sampled(2 * shape.N + order - 1, k + 30), k < 0 || k >= n ? 0.0 : samples(order, k)) << "k = " << k;
  }
  EXPECT_THROW(basisOnSamples(samples.topRows(2), shape, s, 0, 10), std::invalid_argument);  // r = 2 needs 3 rows
}

}  // namespace
}  // namespace koopinv
