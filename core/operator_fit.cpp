// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/operator_fit.h"

#include <stdexcept>

#include <Eigen/SVD>

namespace koopinv {

int keptRank(const Eigen::Ref<const Eigen::VectorXd>& singularValues, double relativeThreshold) {
  const double cutoff = singularValues.size() > 0 ? relativeThreshold * singularValues(0) : 0.0;
  int rank = 0;
  while (rank < singularValues.size() && singularValues(rank) > cutoff) ++rank;
  return rank;
}

OperatorFit fitOperator(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                        double relativeThreshold) {
  if (O.cols() != Od.size()) throw std::invalid_argument("fitOperator: O and O_d differ in samples");
  if (!(relativeThreshold > 0.0 && relativeThreshold < 1.0))
    throw std::invalid_argument("fitOperator: expected a relative threshold in (0, 1)");
  OperatorFit fit;
  fit.threshold = relativeThreshold;
  // O = U S V^T, O^+ = V S^+ U^T, so K = (O_d O^+)^T = U S^+ V^T O_d^T (Eq. (29)).
  Eigen::BDCSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeThinU | Eigen::ComputeThinV);
  fit.singularValues = svd.singularValues();
  fit.rank = keptRank(fit.singularValues, relativeThreshold);
  const int rank = fit.rank;
  const Eigen::VectorXd projected = svd.matrixV().leftCols(rank).transpose() * Od.transpose();
  const Eigen::VectorXd scaled = projected.cwiseQuotient(fit.singularValues.head(rank));
  fit.directions = svd.matrixU().leftCols(rank);
  fit.K = fit.directions * scaled;
  fit.residual = (Od - fit.K.transpose() * O).norm();
  return fit;
}

}  // namespace koopinv
