// SPDX-License-Identifier: GPL-3.0-or-later
// Ridge regularisation of Eq. (28) (regularisation.h): the closed form against fitOperator and
// the augmented least-squares problem, the trade-off path, the choice of lambda by GCV and by
// holdout, the error paths, and noisy identification of the paper's plant.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification.h"
#include "core/reference.h"
#include "core/regularisation.h"
#include "core/simulation.h"
#include "core/study.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

/// A rows x cols matrix of U[-1, 1] entries from Eigen's Random after seeding std::rand: fixed
/// numbers for a given standard library. The statistical tests below have margins of at least
/// a factor 2, so they do not depend on the particular numbers.
Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::srand(seed);
  return Eigen::MatrixXd::Random(rows, cols);
}

/// rows x cols with orthonormal columns (cols <= rows).
Eigen::MatrixXd orthonormalColumns(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  const Eigen::MatrixXd Q = randomMatrix(rows, cols, seed).householderQr().householderQ();
  return Q.leftCols(cols);
}

RegularisationSpec ridgeSpec(LambdaChoice choice, double lambda = 0.0, int every = 5) {
  RegularisationSpec spec;
  spec.ridge = true;
  spec.choice = choice;
  spec.lambda = lambda;
  spec.holdoutEvery = every;
  return spec;
}

/// The message of the std::invalid_argument that ridgeFit throws, or "" if it does not throw.
std::string rejection(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od, double threshold,
                      const RegularisationSpec& spec) {
  try {
    ridgeFit(O, Od, threshold, spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// The ridge solution as an ordinary least-squares problem, solved by column-pivoting QR:
/// [O^T; sqrt(lambda) s_1 I] K = [O_d^T; 0].
Eigen::VectorXd augmentedLeastSquares(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od,
                                      double lambda) {
  const Eigen::Index p = O.rows(), J = O.cols();
  const double s1 = Eigen::JacobiSVD<Eigen::MatrixXd>(O).singularValues()(0);
  Eigen::MatrixXd A(J + p, p);
  A.topRows(J) = O.transpose();
  A.bottomRows(p) = std::sqrt(lambda) * s1 * Eigen::MatrixXd::Identity(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(J + p);
  rhs.head(J) = Od.transpose();
  return A.colPivHouseholderQr().solve(rhs);
}

/// GCV(lambda) = J ||O_d - K^T O||^2 / (J - sum_i s_i^2 / (s_i^2 + lambda s_1^2))^2 with the
/// augmented least-squares K and JacobiSVD's singular values (all of them: for the problems
/// below the rank threshold keeps every one).
double gcvByHand(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od, double lambda) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(O).singularValues();
  double traceH = 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    traceH += s(i) * s(i) / (s(i) * s(i) + lambda * s(0) * s(0));
  const Eigen::VectorXd K = augmentedLeastSquares(O, Od, lambda);
  const double residual = (Od - K.transpose() * O).norm();
  const double J = static_cast<double>(O.cols());
  return J * residual * residual / ((J - traceH) * (J - traceH));
}

/// The holdout criterion with the held-out columns listed: the augmented least-squares fit on
/// the other columns (lambda relative to their own s_1^2), RMS residual on the listed ones.
double holdoutByHand(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od,
                     const std::vector<Eigen::Index>& held, double lambda) {
  const Eigen::Index J = O.cols(), H = static_cast<Eigen::Index>(held.size());
  Eigen::MatrixXd Ofit(O.rows(), J - H), Oheld(O.rows(), H);
  Eigen::RowVectorXd OdFit(J - H), OdHeld(H);
  for (Eigen::Index j = 0, f = 0, h = 0; j < J; ++j) {
    if (h < H && held[static_cast<std::size_t>(h)] == j) {
      Oheld.col(h) = O.col(j);
      OdHeld(h++) = Od(j);
    } else {
      Ofit.col(f) = O.col(j);
      OdFit(f++) = Od(j);
    }
  }
  // The absolute ridge term lambda s_1^2 of all samples, relative to the fitting samples' s_1.
  const double s1 = Eigen::JacobiSVD<Eigen::MatrixXd>(O).singularValues()(0);
  const double s1fit = Eigen::JacobiSVD<Eigen::MatrixXd>(Ofit).singularValues()(0);
  const Eigen::VectorXd K = augmentedLeastSquares(Ofit, OdFit, lambda * (s1 / s1fit) * (s1 / s1fit));
  return (OdHeld - K.transpose() * Oheld).norm() / std::sqrt(static_cast<double>(H));
}

/// The columns j = every - 1, 2 every - 1, ... < J.
std::vector<Eigen::Index> everyKth(Eigen::Index J, int every) {
  std::vector<Eigen::Index> held;
  for (Eigen::Index j = every - 1; j < J; j += every) held.push_back(j);
  return held;
}

/// A noisy errors-in-variables problem like the paper's: O_true of rank 3 (the paper's has rank
/// 2), O = O_true + noise, O_d = K_true^T O_true with K_true in the row space of O_true (the
/// minimum-norm operator, as in the paper's noise-free identification).
struct NoisyProblem {
  Eigen::MatrixXd O;
  Eigen::RowVectorXd Od;
  Eigen::VectorXd Ktrue;
};

NoisyProblem noisyProblem(unsigned seed) {
  const Eigen::Index p = 12, J = 120, q = 3;
  const Eigen::MatrixXd U = orthonormalColumns(p, q, 10 * seed);
  const Eigen::MatrixXd V = orthonormalColumns(J, q, 10 * seed + 1);
  const Eigen::Vector3d s(10.0, 5.0, 10.0 / 3.0);
  const Eigen::MatrixXd Otrue = U * s.asDiagonal() * V.transpose();
  NoisyProblem problem;
  problem.Ktrue = U * randomMatrix(q, 1, 10 * seed + 2);
  problem.Od = problem.Ktrue.transpose() * Otrue;
  problem.O = Otrue + 0.01 * randomMatrix(p, J, 10 * seed + 3);
  return problem;
}

TEST(Regularisation, ChoiceNamesAreTheStudyFileNames) {
  EXPECT_STREQ(lambdaChoiceName(LambdaChoice::fixed), "fixed");
  EXPECT_STREQ(lambdaChoiceName(LambdaChoice::gcv), "gcv");
  EXPECT_STREQ(lambdaChoiceName(LambdaChoice::holdout), "holdout");
}

TEST(Regularisation, TinyLambdaReproducesTruncatedSvdFit) {
  // Full rank, well conditioned, O_d not in the row space of O (a genuine least-squares fit).
  const Eigen::MatrixXd O = randomMatrix(6, 40, 1);
  const Eigen::RowVectorXd Od = randomMatrix(1, 40, 2);
  const OperatorFit plain = fitOperator(O, Od, 1e-8);
  const OperatorFit ridge = ridgeFit(O, Od, 1e-8, ridgeSpec(LambdaChoice::fixed, 1e-14));
  EXPECT_EQ(ridge.rank, 6);
  EXPECT_EQ(ridge.threshold, 1e-8);
  EXPECT_EQ(ridge.lambda, 1e-14);
  EXPECT_TRUE(testing::sameBits(ridge.singularValues, plain.singularValues));  // the same SVD
  // The filter f_i = 1 / (1 + lambda / rho_i^2) differs from 1 by lambda / rho_i^2 < 3e-14
  // (rho_i = s_i / s_1 >= 0.6 here), plus round-off of a condition-2 solve.
  EXPECT_LT((ridge.K - plain.K).norm(), 1e-12 * plain.K.norm());
  EXPECT_NEAR(ridge.residual, plain.residual, 1e-12 * Od.norm());
  EXPECT_EQ(ridge.residual, (Od - ridge.K.transpose() * O).norm());  // the documented residual

  // Rank deficient: O = U diag(3, 1, 0.5, 1e-10) V^T; the threshold drops 1e-10, as fitOperator
  // does, instead of letting lambda = 1e-14 amplify it by 1e10.
  const Eigen::MatrixXd U = orthonormalColumns(4, 4, 3);
  const Eigen::MatrixXd V = orthonormalColumns(30, 5, 4);
  const Eigen::Vector4d s(3.0, 1.0, 0.5, 1e-10);
  const Eigen::MatrixXd Odef = U * s.asDiagonal() * V.leftCols(4).transpose();
  const Eigen::RowVectorXd Oddef =
      (2.0 * V.col(0) - V.col(1) + 0.5 * V.col(3) + 0.3 * V.col(4)).transpose();
  const OperatorFit plainDef = fitOperator(Odef, Oddef, 1e-8);
  const OperatorFit ridgeDef = ridgeFit(Odef, Oddef, 1e-8, ridgeSpec(LambdaChoice::fixed, 1e-14));
  EXPECT_EQ(ridgeDef.rank, 3);
  EXPECT_EQ(ridgeDef.singularValues.size(), 4);  // all of O's, the dropped one included
  // Filter error lambda / rho_3^2 = 1e-14 / (0.5/3)^2 ~ 4e-13 relative.
  EXPECT_LT((ridgeDef.K - plainDef.K).norm(), 1e-11 * plainDef.K.norm());
  // The residual keeps O_d's parts along v4 and v5: sqrt(0.25 + 0.09); 1e-12 as in fitOperator's
  // test (the SVD's accuracy for this spectrum).
  EXPECT_NEAR(ridgeDef.residual, std::sqrt(0.25 + 0.09), 1e-12);
}

TEST(Regularisation, EqualsAugmentedLeastSquares) {
  const Eigen::MatrixXd O = randomMatrix(6, 40, 5);
  const Eigen::RowVectorXd Od = randomMatrix(1, 40, 6);
  for (const double lambda : {1e-6, 1e-3, 0.1, 1.0, 10.0}) {
    const OperatorFit fit = ridgeFit(O, Od, 1e-8, ridgeSpec(LambdaChoice::fixed, lambda));
    const Eigen::VectorXd expected = augmentedLeastSquares(O, Od, lambda);
    EXPECT_EQ(fit.lambda, lambda);
    // Both are backward stable; the augmented matrix has condition <= cond(O) ~ 2, so they
    // agree to a small multiple of eps.
    EXPECT_LT((fit.K - expected).norm(), 1e-13 * expected.norm()) << "lambda " << lambda;
    // Regularisation is doing something: K differs from the unregularised one beyond that.
    if (lambda >= 1e-3) {
      EXPECT_GT((fit.K - fitOperator(O, Od, 1e-8).K).norm(), 1e-5 * expected.norm());
    }
  }
}

TEST(Regularisation, PathIsLogGridWithMonotoneTradeOff) {
  const NoisyProblem problem = noisyProblem(1);
  for (const RegularisationSpec& spec :
       {ridgeSpec(LambdaChoice::fixed, 1e-3), ridgeSpec(LambdaChoice::gcv),
        ridgeSpec(LambdaChoice::holdout)}) {
    const OperatorFit fit = ridgeFit(problem.O, problem.Od, 1e-8, spec);
    const RegularisationPath& path = fit.path;
    ASSERT_EQ(path.lambda.size(), static_cast<std::size_t>(kPathPoints));
    ASSERT_EQ(path.criterion.size(), path.lambda.size());
    ASSERT_EQ(path.residual.size(), path.lambda.size());
    ASSERT_EQ(path.norm.size(), path.lambda.size());
    EXPECT_EQ(path.lambda.front(), kSmallestLambda);  // inclusive ends, exactly
    EXPECT_EQ(path.lambda.back(), kLargestLambda);
    for (std::size_t k = 1; k < path.lambda.size(); ++k) {
      // 8 points per decade: ratio 10^(1/8), to the rounding of pow (a few ulps).
      EXPECT_NEAR(path.lambda[k] / path.lambda[k - 1], std::pow(10.0, 0.125), 1e-13);
      // The filter factors are written so that rounding keeps them monotone: exact
      // monotonicity, no tolerance.
      EXPECT_LE(path.norm[k], path.norm[k - 1]) << "k " << k;
      EXPECT_GE(path.residual[k], path.residual[k - 1]) << "k " << k;
    }
    // And the trade-off is real: ||K|| shrinks, the residual grows.
    EXPECT_LT(path.norm.back(), 0.5 * path.norm.front());
    EXPECT_GT(path.residual.back(), 2.0 * path.residual.front());
  }
  // The path's residual (from the SVD) is ||O_d - K_lambda^T O|| computed directly; 1e-12
  // relative to ||O_d||: both are round-off of sums of O(||O_d||) terms.
  const OperatorFit gcv = ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
  for (const std::size_t k : std::vector<std::size_t>{0, 40, 90, 112}) {
    const OperatorFit fixed =
        ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::fixed, gcv.path.lambda[k]));
    EXPECT_NEAR(gcv.path.residual[k], fixed.residual, 1e-12 * problem.Od.norm()) << "k " << k;
    EXPECT_NEAR(gcv.path.norm[k], fixed.K.norm(), 1e-12 * fixed.K.norm()) << "k " << k;
  }
}

TEST(Regularisation, FixedPathCriterionIsGcvByHand) {
  const NoisyProblem problem = noisyProblem(2);
  const OperatorFit fixed =
      ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::fixed, 0.5));
  const OperatorFit gcv = ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
  EXPECT_EQ(fixed.path.criterion, gcv.path.criterion);  // fixed reports the GCV curve
  for (const std::size_t k : std::vector<std::size_t>{0, 56, 80, 112}) {
    const double expected = gcvByHand(problem.O, problem.Od, fixed.path.lambda[k]);
    // Two backward-stable computations of a residual of ~1e-2 (the noise) or more from data of
    // size ~1 and condition <= 400: 1e-9 relative is far above their round-off.
    EXPECT_NEAR(fixed.path.criterion[k], expected, 1e-9 * expected) << "k " << k;
  }
}

TEST(Regularisation, RefinementImprovesOnTheGrid) {
  const NoisyProblem problem = noisyProblem(4);
  const std::vector<Eigen::Index> held = everyKth(problem.O.cols(), 5);
  const auto gcv = [&problem](double lambda) { return gcvByHand(problem.O, problem.Od, lambda); };
  const auto holdout = [&problem, &held](double lambda) {
    return holdoutByHand(problem.O, problem.Od, held, lambda);
  };
  for (const LambdaChoice choice : {LambdaChoice::gcv, LambdaChoice::holdout}) {
    const OperatorFit fit = ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(choice));
    const std::vector<double>& c = fit.path.criterion;
    std::size_t best = 0;
    for (std::size_t k = 1; k < c.size(); ++k)
      if (c[k] < c[best]) best = k;
    const double chosen = choice == LambdaChoice::gcv ? gcv(fit.lambda) : holdout(fit.lambda);
    const double grid =
        choice == LambdaChoice::gcv ? gcv(fit.path.lambda[best]) : holdout(fit.path.lambda[best]);
    // The refined lambda is better than the best grid point by more than the ~1e-12 relative
    // error of the hand computation (observed: 1.4e-4 GCV, 3.2e-4 holdout).
    EXPECT_LT(chosen, grid * (1.0 - 1e-9)) << lambdaChoiceName(choice);
    // And it is a minimum: 0.001 decade either side is worse (the criterion's curvature,
    // ~0.07 relative per squared decade here, makes that ~7e-8 relative against ~1e-12
    // round-off). Golden section resolves ~1e-9 decades.
    for (const double factor : {std::pow(10.0, -0.001), std::pow(10.0, 0.001)}) {
      const double beside = choice == LambdaChoice::gcv ? gcv(fit.lambda * factor)
                                                        : holdout(fit.lambda * factor);
      EXPECT_GT(beside, chosen) << lambdaChoiceName(choice) << " factor " << factor;
    }
  }
}

TEST(Regularisation, TiesGoToTheFirstGridPoint) {
  // O_d = 0: every K_lambda is 0 and every criterion is 0, a tie over the whole grid. The
  // first minimum is the smallest lambda and the refinement, not strictly better, keeps it.
  const Eigen::MatrixXd O = randomMatrix(4, 30, 21);
  const Eigen::RowVectorXd Od = Eigen::RowVectorXd::Zero(30);
  for (const LambdaChoice choice : {LambdaChoice::gcv, LambdaChoice::holdout}) {
    const OperatorFit fit = ridgeFit(O, Od, 1e-8, ridgeSpec(choice));
    EXPECT_EQ(fit.lambda, kSmallestLambda) << lambdaChoiceName(choice);
    EXPECT_EQ(fit.K.norm(), 0.0);
    EXPECT_EQ(fit.residual, 0.0);
  }
}

TEST(Regularisation, GcvAndHoldoutBeatUnregularisedFitOnNoisyData) {
  // Noise of 0.01 per entry gives O 9 singular values of ~ 0.01 sqrt(120 / 3) ~ 0.06 that the
  // rank threshold keeps; the unregularised fit divides by them. The best lambda is near
  // (noise / s_1)^2 ~ 1e-5 .. 1e-3.
  double plain = 0.0, gcv = 0.0, holdout = 0.0;
  const int seeds = 8;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const NoisyProblem problem = noisyProblem(seed);
    const OperatorFit p = fitOperator(problem.O, problem.Od, 1e-8);
    const OperatorFit g = ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
    const OperatorFit h = ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::holdout));
    EXPECT_EQ(p.rank, 12);  // the noise makes O full rank
    // Sensible: neither the grid's small end (no regularisation) nor its large end; the
    // observed choices lie in 5e-5 .. 2e-3, more than a decade inside these bounds.
    for (const double lambda : {g.lambda, h.lambda}) {
      EXPECT_GT(lambda, 1e-7) << "seed " << seed;
      EXPECT_LT(lambda, 1e-1) << "seed " << seed;
    }
    plain += (p.K - problem.Ktrue).norm() / seeds;
    gcv += (g.K - problem.Ktrue).norm() / seeds;
    holdout += (h.K - problem.Ktrue).norm() / seeds;
  }
  // Observed: 0.24 unregularised, 0.063 GCV, 0.035 holdout; a factor 2 leaves a margin for
  // another standard library's random numbers.
  EXPECT_LT(gcv, 0.5 * plain);
  EXPECT_LT(holdout, 0.5 * plain);
}

TEST(Regularisation, GcvOnConsistentDataPicksTheSmallEnd) {
  // O_d = K^T O exactly: the residual is round-off at the smallest lambda and grows like
  // lambda ||c|| / rho^2 beyond it, so GCV is smallest at the grid's small end.
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Eigen::MatrixXd O = randomMatrix(6, 40, 100 + seed);
    const Eigen::VectorXd K = randomMatrix(6, 1, 200 + seed);
    const Eigen::RowVectorXd Od = K.transpose() * O;
    const OperatorFit fit = ridgeFit(O, Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
    EXPECT_GE(fit.lambda, kSmallestLambda) << "seed " << seed;
    EXPECT_LE(fit.lambda, fit.path.lambda[1]) << "seed " << seed;  // the first grid interval
    // lambda / rho_min^2 < 4e-14 relative filter error (rho_min >= 0.5), plus round-off.
    EXPECT_LT((fit.K - K).norm(), 1e-12 * K.norm()) << "seed " << seed;
    // The residual at the smallest lambda is ~ 1e-14 ||c|| / rho_min^2 ~ 2e-14 ||O_d||.
    EXPECT_LT(fit.path.residual.front(), 1e-12 * Od.norm()) << "seed " << seed;
    EXPECT_LT(fit.residual, 1e-12 * Od.norm()) << "seed " << seed;
  }
}

TEST(Regularisation, SmallPathResidualIsResolved) {
  // O_d = K^T O + 1e-10 w with w a unit vector orthogonal to the rows of O: the residual is
  // 1e-10 at every small lambda. The part of O_d outside the kept right singular vectors is
  // formed as a vector (error ~ eps ||O_d|| ~ 1e-15), not as ||O_d||^2 - ||c||^2, whose
  // cancellation would leave an error of ~ sqrt(eps) ||O_d|| ~ 1e-7.
  const Eigen::MatrixXd O = randomMatrix(6, 40, 22);
  const Eigen::VectorXd K = randomMatrix(6, 1, 23);
  const Eigen::MatrixXd Q = Eigen::MatrixXd(O.transpose()).householderQr().householderQ();
  const Eigen::RowVectorXd Od = K.transpose() * O + 1e-10 * Q.col(6).transpose();
  const OperatorFit fit = ridgeFit(O, Od, 1e-8, ridgeSpec(LambdaChoice::fixed, 1e-14));
  // 1e-4 relative: the 1e-15 round-off above, and the lambda part ~ 1e-13 adds in quadrature.
  EXPECT_NEAR(fit.path.residual.front(), 1e-10, 1e-14);
  EXPECT_NEAR(fit.residual, 1e-10, 1e-14);  // computed directly, as a check of the construction
}

TEST(Regularisation, ChosenLambdaLiesNextToGridMinimumAndReplaysBitForBit) {
  const NoisyProblem problem = noisyProblem(3);
  for (const RegularisationSpec& spec :
       {ridgeSpec(LambdaChoice::gcv), ridgeSpec(LambdaChoice::holdout, 0.0, 3)}) {
    const OperatorFit a = ridgeFit(problem.O, problem.Od, 1e-8, spec);
    const OperatorFit b = ridgeFit(problem.O, problem.Od, 1e-8, spec);
    EXPECT_GE(a.lambda, kSmallestLambda);
    EXPECT_LE(a.lambda, kLargestLambda);
    // Golden-section refinement stays between the grid neighbours of the first grid minimum.
    const std::vector<double>& c = a.path.criterion;
    std::size_t best = 0;
    for (std::size_t k = 1; k < c.size(); ++k)
      if (c[k] < c[best]) best = k;
    ASSERT_GT(best, 0u);  // an interior minimum on this problem
    ASSERT_LT(best, c.size() - 1);
    EXPECT_GE(a.lambda, a.path.lambda[best - 1]);
    EXPECT_LE(a.lambda, a.path.lambda[best + 1]);
    // Determinism: the same data give the same bits.
    EXPECT_EQ(a.lambda, b.lambda);
    EXPECT_TRUE(testing::sameBits(a.K, b.K));
    EXPECT_EQ(a.residual, b.residual);
    EXPECT_EQ(a.path.criterion, b.path.criterion);
    EXPECT_EQ(a.path.residual, b.path.residual);
    EXPECT_EQ(a.path.norm, b.path.norm);
    // The final K is the fit on all samples at the chosen lambda.
    const OperatorFit all =
        ridgeFit(problem.O, problem.Od, 1e-8, ridgeSpec(LambdaChoice::fixed, a.lambda));
    EXPECT_TRUE(testing::sameBits(a.K, all.K));
  }
}

TEST(Regularisation, HoldoutCriterionUsesTheDocumentedColumns) {
  // By hand: held out are j = 3, 7, 11, 15, 19 (k = 4); fit on the other 15 columns with the
  // ridge term lambda s_1^2 of all 20, RMS residual on the held-out 5.
  const int every = 4;
  const Eigen::MatrixXd O = randomMatrix(3, 20, 9);
  const Eigen::RowVectorXd Od = randomMatrix(1, 20, 10);
  const std::vector<Eigen::Index> held{3, 7, 11, 15, 19};
  const OperatorFit fit = ridgeFit(O, Od, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, every));
  for (const std::size_t k : std::vector<std::size_t>{0, 60, 100, 112}) {
    const double expected = holdoutByHand(O, Od, held, fit.path.lambda[k]);
    // Two backward-stable solves of a condition ~ 1.5 problem: 1e-12 relative.
    EXPECT_NEAR(fit.path.criterion[k], expected, 1e-12 * expected) << "k " << k;
  }

  // Poisoned held-out columns: O_d = K^T O except +1 on the held-out columns. The fit on the
  // clean columns recovers K, so at the smallest lambda the criterion is the poison's RMS, 1;
  // with any other split the fit would see the poison and the criterion would differ.
  const Eigen::VectorXd Ktrue = randomMatrix(3, 1, 11);
  Eigen::RowVectorXd poisoned = Ktrue.transpose() * O;
  const Eigen::RowVectorXd clean = poisoned;
  for (Eigen::Index j = every - 1; j < 20; j += every) poisoned(j) += 1.0;
  const OperatorFit seen =
      ridgeFit(O, poisoned, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, every));
  // Filter error at lambda = 1e-14 and round-off: 1e-12.
  EXPECT_NEAR(seen.path.criterion.front(), 1.0, 1e-12);
  const OperatorFit unseen =
      ridgeFit(O, clean, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, every));
  EXPECT_LT(unseen.path.criterion.front(), 1e-12);
  // The same poison on a fitting column (j = 0) reaches the fit, not only the criterion.
  Eigen::RowVectorXd fitPoisoned = clean;
  fitPoisoned(0) += 1.0;
  const OperatorFit reached =
      ridgeFit(O, fitPoisoned, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, every));
  EXPECT_GT(reached.path.criterion.front(), 1e-3);
  EXPECT_LT(reached.path.criterion.front(), 0.9);
}

TEST(Regularisation, RejectsBadArguments) {
  const Eigen::MatrixXd O = randomMatrix(3, 10, 12);
  const Eigen::RowVectorXd Od = randomMatrix(1, 10, 13);
  RegularisationSpec off = ridgeSpec(LambdaChoice::gcv);
  off.ridge = false;
  EXPECT_NE(rejection(O, Od, 1e-8, off).find("ridge is false"), std::string::npos);
  EXPECT_NE(rejection(O, Od, 1e-8, ridgeSpec(LambdaChoice::fixed, 0.0)).find("lambda is 0;"),
            std::string::npos);
  EXPECT_NE(rejection(O, Od, 1e-8, ridgeSpec(LambdaChoice::fixed, -0.5)).find("lambda is -0.5;"),
            std::string::npos);
  EXPECT_NE(rejection(O, Od, 1e-8,
                      ridgeSpec(LambdaChoice::fixed, std::numeric_limits<double>::quiet_NaN()))
                .find("expected a finite number > 0"),
            std::string::npos);
  EXPECT_NE(rejection(O, Od, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, 1))
                .find("holdout_every is 1; expected an integer >= 2"),
            std::string::npos);
  EXPECT_NE(rejection(O, Od, 1e-8, ridgeSpec(LambdaChoice::holdout, 0.0, 0))
                .find("holdout_every is 0"),
            std::string::npos);
  // 11 samples with k = 12: nothing held out. 2 samples with k = 2: one left for fitting.
  EXPECT_NE(rejection(randomMatrix(3, 11, 14), randomMatrix(1, 11, 15), 1e-8,
                      ridgeSpec(LambdaChoice::holdout, 0.0, 12))
                .find("leaves 11 for fitting and 0 held out"),
            std::string::npos);
  EXPECT_NE(rejection(randomMatrix(3, 2, 16), randomMatrix(1, 2, 17), 1e-8,
                      ridgeSpec(LambdaChoice::holdout, 0.0, 2))
                .find("leaves 1 for fitting and 1 held out"),
            std::string::npos);
  // The smallest accepted split: 3 samples, k = 2, two fitting and one held out.
  EXPECT_EQ(rejection(randomMatrix(3, 3, 18), randomMatrix(1, 3, 19), 1e-8,
                      ridgeSpec(LambdaChoice::holdout, 0.0, 2)),
            "");
  EXPECT_NE(rejection(O, randomMatrix(1, 9, 20), 1e-8, ridgeSpec(LambdaChoice::gcv))
                .find("O has 10 samples and O_d 9"),
            std::string::npos);
  EXPECT_NE(rejection(O, Od, 1.0, ridgeSpec(LambdaChoice::gcv)).find("relative threshold is 1;"),
            std::string::npos);
  Eigen::MatrixXd bad = O;
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_NE(rejection(bad, Od, 1e-8, ridgeSpec(LambdaChoice::gcv)).find("not finite"),
            std::string::npos);
}

/// The paper's identification experiments (testing::paperCase()) with disturbance levels
/// a_w = a_h = `level`: O (42 x 100) and O_d = y_d(t_j) (Eq. (27)).
struct PaperData {
  Eigen::MatrixXd O;
  Eigen::RowVectorXd Od;
};

PaperData paperData(double level, std::uint64_t seed) {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{level, level, spec.simulation.step};
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  PaperData data;
  data.O = averagedOutputs(spec.plant, disc, experimentInputs(spec.reference, plan), plan, seed);
  const SampleSpec& samples = spec.identification.samples;
  data.Od.resize(samples.count);
  for (int j = 0; j < samples.count; ++j)
    data.Od(j) = referenceValue(spec.reference, samples.time(j), 0);
  return data;
}

TEST(Regularisation, PaperPlantNoisyIdentification) {
  // Noise-free, O has rank 2 (one sinusoid, operator_fit.h) and GCV leaves the fit alone.
  const PaperData clean = paperData(0.0, 1);
  const OperatorFit reference = fitOperator(clean.O, clean.Od, 1e-8);
  ASSERT_EQ(reference.rank, 2);
  const OperatorFit cleanGcv = ridgeFit(clean.O, clean.Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
  EXPECT_LE(cleanGcv.lambda, cleanGcv.path.lambda[1]);
  // lambda / rho_2^2 ~ 1e-14 / 0.34: 1e-12 relative leaves room for round-off.
  EXPECT_LT((cleanGcv.K - reference.K).norm(), 1e-12 * reference.K.norm());

  // With a_w = a_h = 0.05 the noise fills the other 40 singular values (~0.6 .. 3e-3 against
  // s_2 ~ 44); the threshold keeps them and the unregularised K is mostly noise.
  double plain = 0.0, gcv = 0.0, holdout = 0.0;
  const int seeds = 3;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const PaperData noisy = paperData(0.05, seed);
    const OperatorFit p = fitOperator(noisy.O, noisy.Od, 1e-8);
    EXPECT_EQ(p.rank, 42);
    const OperatorFit g = ridgeFit(noisy.O, noisy.Od, 1e-8, ridgeSpec(LambdaChoice::gcv));
    const OperatorFit h = ridgeFit(noisy.O, noisy.Od, 1e-8, ridgeSpec(LambdaChoice::holdout));
    plain += (p.K - reference.K).norm() / seeds;
    gcv += (g.K - reference.K).norm() / seeds;
    holdout += (h.K - reference.K).norm() / seeds;
  }
  // Observed (relative to ||K_0|| = 0.109): 18 unregularised, 0.12 GCV, 0.05 holdout. The
  // bounds keep a factor 2 of margin on the ridge side and state the failure it fixes.
  const double size = reference.K.norm();
  EXPECT_GT(plain, 5.0 * size);
  EXPECT_LT(gcv, 0.25 * size);
  EXPECT_LT(holdout, 0.25 * size);
}

}  // namespace
}  // namespace koopinv
