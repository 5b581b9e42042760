// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/identification.h"

#include <limits>
#include <stdexcept>

#include <Eigen/SVD>

#include "core/random_stream.h"

namespace koopinv {

OperatorFit fitOperator(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od,
                        double relativeThreshold) {
  if (O.cols() != Od.size()) throw std::invalid_argument("fitOperator: O and O_d differ in samples");
  if (!(relativeThreshold > 0.0 && relativeThreshold < 1.0))
    throw std::invalid_argument("fitOperator: expected a relative threshold in (0, 1)");
  OperatorFit fit;
  fit.threshold = relativeThreshold;
  // O = U S V^T, O^+ = V S^+ U^T, so K = (O_d O^+)^T = U S^+ V^T O_d^T (Eq. (29)).
  Eigen::BDCSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeThinU | Eigen::ComputeThinV);
  fit.singularValues = svd.singularValues();
  const double cutoff =
      fit.singularValues.size() > 0 ? relativeThreshold * fit.singularValues(0) : 0.0;
  int rank = 0;
  while (rank < fit.singularValues.size() && fit.singularValues(rank) > cutoff) ++rank;
  fit.rank = rank;
  const Eigen::VectorXd projected = svd.matrixV().leftCols(rank).transpose() * Od.transpose();
  const Eigen::VectorXd scaled = projected.cwiseQuotient(fit.singularValues.head(rank));
  fit.K = svd.matrixU().leftCols(rank) * scaled;
  fit.residual = (Od - fit.K.transpose() * O).norm();
  return fit;
}

Eigen::MatrixXd measureOutputs(const Plant& plant, const Discretisation& discretisation,
                               const Eigen::MatrixXd& basis, const ExperimentPlan& plan,
                               std::uint64_t seed, int repetition) {
  BatchRequest request;
  request.inputs = &basis;
  request.steps = plan.sampleSteps.back();  // each experiment runs from x0 to the last sample
  request.recordAt = plan.sampleSteps;
  request.disturbance = plan.disturbance;
  request.divergenceBound = std::numeric_limits<double>::infinity();
  if (plan.disturbance.active()) {
    for (Eigen::Index i = 0; i < basis.rows(); ++i)
      request.streams.push_back(streamKey(seed, Phase::identification,
                                          static_cast<std::uint64_t>(repetition),
                                          static_cast<std::uint64_t>(i)));
  }
  return simulateBatch(plant, discretisation, request).measured;  // Eq. (25)-(26): one row per phi_i
}

Eigen::MatrixXd averagedOutputs(const Plant& plant, const Discretisation& disc,
                                const Eigen::MatrixXd& basis, const ExperimentPlan& plan,
                                std::uint64_t seed) {
  if (plan.sampleSteps.empty() || plan.repetitions < 1)
    throw std::invalid_argument("averagedOutputs: expected samples and at least one repetition");
  if (disc.method != plan.method || disc.step != plan.step)
    throw std::invalid_argument("averagedOutputs: the discretisation does not match the plan");
  Eigen::MatrixXd O = measureOutputs(plant, disc, basis, plan, seed, 0);
  // Without disturbance every repetition is the same experiment: averaging would change
  // nothing but round-off.
  if (!plan.disturbance.active()) return O;
  for (int m = 1; m < plan.repetitions; ++m) O += measureOutputs(plant, disc, basis, plan, seed, m);
  O /= static_cast<double>(plan.repetitions);  // Theorem 2: the Monte Carlo mean
  return O;
}

}  // namespace koopinv
