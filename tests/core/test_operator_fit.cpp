// SPDX-License-Identifier: GPL-3.0-or-later
// Eq. (29), K^T = O_d O^+ through a truncated SVD with an explicit relative rank threshold
// (fitOperator, OperatorFit): the generating operator recovered on a full-rank problem, the
// threshold dropping small singular values, and the refused arguments.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/operator_fit.h"
#include "fixed_matrix.h"

namespace koopinv {
namespace {

using testing::fixedMatrix;

TEST(Identification, FitRecoversGeneratingOperatorOnFullRankProblem) {
  const Eigen::MatrixXd O = fixedMatrix(6, 40, 21);
  Eigen::VectorXd K(6);
  K << 0.5, -1.25, 2.0, 0.0, 3.5, -0.75;
  const Eigen::RowVectorXd Od = K.transpose() * O;
  const OperatorFit fit = fitOperator(O, Od, 1e-8);
  EXPECT_EQ(fit.rank, 6);
  EXPECT_EQ(fit.threshold, 1e-8);
  ASSERT_EQ(fit.singularValues.size(), 6);
  for (Eigen::Index i = 1; i < 6; ++i) EXPECT_GE(fit.singularValues(i - 1), fit.singularValues(i));
  const double condition = fit.singularValues(0) / fit.singularValues(5);
  // Backward-stable SVD solve: error ~ condition * eps relative (condition ~ 3 here).
  EXPECT_LT((fit.K - K).norm(), 1e-13 * condition * K.norm());
  EXPECT_LT(fit.residual, 1e-13 * Od.norm());  // exactly solvable: round-off only
}

TEST(Identification, RankThresholdDropsSmallSingularValues) {
  // O = U diag(3, 1, 0.5, 1e-10) V^T with orthonormal U (4 x 4) and V (30 x 5): the fifth
  // column of V is orthogonal to the row space of O.
  const Eigen::MatrixXd U = fixedMatrix(4, 4, 31).householderQr().householderQ();
  const Eigen::MatrixXd V =
      Eigen::MatrixXd(fixedMatrix(30, 5, 32).householderQr().householderQ()).leftCols(5);
  const Eigen::Vector4d s(3.0, 1.0, 0.5, 1e-10);
  const Eigen::MatrixXd O = U * s.asDiagonal() * V.leftCols(4).transpose();
  // O_d = 2 v1 - v2 + 0.5 v4 + 0.3 v5.
  const Eigen::RowVectorXd Od =
      (2.0 * V.col(0) - V.col(1) + 0.5 * V.col(3) + 0.3 * V.col(4)).transpose();

  const OperatorFit kept3 = fitOperator(O, Od, 1e-8);  // 1e-10 < 1e-8 * 3: dropped
  EXPECT_EQ(kept3.rank, 3);
  // K = sum_(i <= 3) u_i (v_i . O_d) / s_i.
  const Eigen::Vector4d expected3 = U.col(0) * (2.0 / 3.0) + U.col(1) * (-1.0 / 1.0);
  // The SVD of a matrix with singular values 3..1e-10 recovers U, V to ~eps s1 / gap: 1e-12.
  EXPECT_LT((kept3.K - expected3).norm(), 1e-12);
  // Residual: the parts of O_d along v4 and v5, sqrt(0.25 + 0.09).
  EXPECT_NEAR(kept3.residual, std::sqrt(0.25 + 0.09), 1e-12);
  EXPECT_NEAR(kept3.singularValues(3), 1e-10, 1e-15);  // reported, though not used

  const OperatorFit kept4 = fitOperator(O, Od, 1e-12);  // 1e-10 > 1e-12 * 3: kept
  EXPECT_EQ(kept4.rank, 4);
  // Keeping the tiny singular value adds 0.5 / 1e-10 u4: K changes wildly (why the threshold is explicit, operator_fit.h) while the
  // residual drops only by the v4 part.
  EXPECT_GT(kept4.K.norm(), 1e9);
  EXPECT_NEAR(kept4.residual, 0.3, 1e-5);  // 1e-5: the SVD's error in u4 is amplified by 1/s4
}

TEST(Identification, FitRejectsBadArguments) {
  const Eigen::MatrixXd O = fixedMatrix(3, 10, 41);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(9), 1e-8), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), 0.0), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), 1.0), std::invalid_argument);
  EXPECT_THROW(fitOperator(O, Eigen::RowVectorXd::Ones(10), -1e-8), std::invalid_argument);
}

TEST(Identification, TheRankRuleKeepsTheSingularValuesAboveTheRelativeThreshold) {
  // tau = 1e-8 with s_1 = 4: the cutoff is 4e-8 (exact in binary to the last bit is not needed:
  // the values below are chosen well apart from it, and one equal to it).
  const Eigen::VectorXd s{{4.0, 2.0, 5e-8, 3e-8, 0.0}};
  EXPECT_EQ(keptRank(s, 1e-8), 3);
  EXPECT_EQ(keptRank(s, 0.5), 1);     // 2 is not above 0.5 * 4: the rule is strict
  EXPECT_EQ(keptRank(s, 0.4999), 2);
  EXPECT_EQ(keptRank(Eigen::VectorXd{{4.0, 1.0}}, 0.25), 1);  // s_2 equal to tau s_1 is dropped
  EXPECT_EQ(keptRank(Eigen::VectorXd::Zero(3), 1e-8), 0);  // a zero O keeps nothing
  EXPECT_EQ(keptRank(Eigen::VectorXd(), 1e-8), 0);
  // fitOperator reports the rank the rule gives.
  const Eigen::MatrixXd O = fixedMatrix(4, 7, 3);
  const Eigen::RowVectorXd Od = Eigen::RowVectorXd::LinSpaced(7, -1.0, 1.0);
  const OperatorFit fit = fitOperator(O, Od, 1e-8);
  EXPECT_EQ(fit.rank, keptRank(fit.singularValues, 1e-8));
}

}  // namespace
}  // namespace koopinv
