// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file regularisation.h
/// Tikhonov (ridge) regularisation of Eq. (28): with a rich training signal O has full rank and
/// measurement noise in O goes straight into K. The regularised operator is
///
///     K_lambda = argmin_K ||O_d - K^T O||^2 + lambda s_1^2 ||K||^2
///              = U diag( s_i / (s_i^2 + lambda s_1^2) ) V^T O_d^T     (O = U S V^T, thin SVD)
///
/// over the singular values kept by the relative rank threshold (identification.h). lambda is
/// relative to s_1^2, the largest squared singular value of O, so it does not depend on the
/// scale of the data. It is fixed, or chosen from the training data alone:
///
/// - gcv: generalised cross-validation (Golub, Heath and Wahba 1979) over the J samples,
///
///       GCV(lambda) = J ||O_d - K_lambda^T O||^2 / (J - trace H(lambda))^2,
///       trace H = sum_i f_i,   f_i = s_i^2 / (s_i^2 + lambda s_1^2);
///
/// - holdout: every `holdout_every`-th sample (j = holdout_every - 1, 2 holdout_every - 1, ...)
///   is held out, K_lambda is fitted on the rest and the criterion is the RMS residual on the
///   held-out samples; K is then fitted on all samples with the chosen lambda. The fit on the
///   rest uses its own thin SVD and the same relative threshold, with the same absolute ridge
///   term lambda s_1^2 (s_1 of all samples), so the lambda chosen is the lambda applied.
///
/// The choice minimises the criterion over a fixed logarithmic grid of lambda (kPathPoints
/// points from kSmallestLambda to kLargestLambda), refined by golden-section search in
/// log lambda between the grid neighbours of the best point (the first on ties; a fixed 40
/// iterations; the refined point replaces the grid point only if its criterion is strictly
/// smaller). The grid, its criterion and the trade-off (residual and ||K|| per lambda) are
/// returned for the report; every number is a deterministic function of O and O_d.

#include <vector>

#include <Eigen/Dense>

#include "core/operator_fit.h"

namespace koopinv {

enum class LambdaChoice { fixed, gcv, holdout };

/// The study-file names: a number (fixed), "gcv", "holdout".
const char* lambdaChoiceName(LambdaChoice choice);

struct RegularisationSpec {
  bool ridge = false;                 ///< false: the plain truncated SVD of Eq. (29)
  LambdaChoice choice = LambdaChoice::fixed;
  double lambda = 0.0;                ///< relative to s_1^2; used when choice is fixed
  int holdoutEvery = 5;              ///< holdout: every k-th sample held out, k >= 2
};

inline constexpr int kPathPoints = 113;          ///< 8 per decade over 14 decades, plus one
inline constexpr double kSmallestLambda = 1e-14;
inline constexpr double kLargestLambda = 1.0;

/// Eq. (28) with the ridge term. Returns the fit with `lambda` set to the value used and, for
/// every choice (fixed included), `path` filled over the grid: the criterion is GCV for fixed
/// and gcv, the held-out RMS residual for holdout. Throws std::invalid_argument for a
/// non-positive fixed lambda, holdout_every < 2, or fewer than two samples left for fitting.
OperatorFit ridgeFit(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                     double relativeThreshold, const RegularisationSpec& spec);

}  // namespace koopinv
