// SPDX-License-Identifier: GPL-3.0-or-later
// The Koopman-type operator (koopman_operator.h): the basis Phi on the grid, Definition 1
// (Eq. (8)), with its rows in the advance-first order, and the input u = <K, Phi> of Eq. (9).
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/koopman_operator.h"
#include "core/reference.h"
#include "fixed_matrix.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using testing::fixedMatrix;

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

}  // namespace
}  // namespace koopinv
