// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file operator_fit.h
/// The fit of the operator K from the output matrix O, Eqs. (28)-(29), and the one rank rule of
/// every fit.
///
/// | symbol | size        | meaning                                                       |
/// |--------|-------------|---------------------------------------------------------------|
/// | O      | p x J       | the outputs of the experiments at the sample times, p = 2N + r (identification.h) |
/// | O_d    | 1 x J       | y_d(t_j), Eq. (27)                                            |
/// | K      | p x 1       | minimiser of ||O_d - K^T O||, Eq. (28)                        |
/// | s_i    | min(p, J)   | the singular values of O, decreasing                          |
/// | tau    | scalar      | the relative rank threshold, 0 < tau < 1                      |
///
/// Eq. (29), K^T = O_d O^+, through the thin SVD of O itself:
///
///     O = U S V^T                                   U: p x q, S = diag(s_1 >= ... >= s_q), V: J x q
///     k = #{ i : s_i > tau s_1 }                    the rank rule (keptRank)
///     K = U_k S_k^-1 V_k^T O_d^T                    (K^T = O_d V_k S_k^-1 U_k^T = O_d O_k^+)
///
/// The relative threshold is explicit and recorded because the paper's O is numerically rank
/// deficient (rank 2 for a single sinusoid: each shifted copy of a sine is a combination of
/// two): a default of the kind max(p, J) eps s_1 can keep a singular value that is round-off
/// and change K by orders of magnitude. The ridge fit (regularisation.h) keeps the same k
/// singular values by the same rule.

#include <vector>

#include <Eigen/Dense>

namespace koopinv {

/// The trade-off of a regularised fit over its lambda grid (regularisation.h); empty when the
/// fit is not regularised.
struct RegularisationPath {
  std::vector<double> lambda;     ///< relative to s_1^2, increasing
  std::vector<double> criterion;  ///< GCV, or the held-out RMS residual
  std::vector<double> residual;   ///< ||O_d - K_lambda^T O||_2 on all samples
  std::vector<double> norm;       ///< ||K_lambda||_2
};

/// The result of Eq. (29), or of the ridge fit: K with its numerical quality. Plain value.
struct OperatorFit {
  Eigen::VectorXd K;               ///< p x 1
  Eigen::VectorXd singularValues;  ///< of O, decreasing
  int rank = 0;                    ///< k, the number of singular values kept
  double threshold = 0.0;          ///< tau, the relative threshold used
  double residual = 0.0;           ///< ||O_d - K^T O||_2
  Eigen::MatrixXd directions;      ///< p x k: U_k, the left singular vectors of the kept s_i
  double lambda = 0.0;             ///< ridge lambda relative to s_1^2; 0 without regularisation
  RegularisationPath path;         ///< the ridge trade-off; empty without regularisation
};

/// The rank rule: the number of leading singular values with s_i > tau s_1 (0 when there are
/// none, or s_1 is 0). `singularValues` must be decreasing.
int keptRank(const Eigen::Ref<const Eigen::VectorXd>& singularValues, double relativeThreshold);

/// Eq. (29) through the truncated SVD with the relative threshold tau. O is p x J, Od is 1 x J.
/// Throws std::invalid_argument when the sample counts differ or tau is not in (0, 1).
OperatorFit fitOperator(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                        double relativeThreshold);

}  // namespace koopinv
