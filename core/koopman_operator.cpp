// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/koopman_operator.h"

#include <stdexcept>

namespace koopinv {

Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index last) {
  return basisOnGrid(reference, shape, step, dtSteps, 0, last);
}

Eigen::MatrixXd basisOnGrid(const Reference& reference, const OperatorShape& shape, double step,
                            Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last) {
  if (shape.N < 1 || shape.r < 0 || dtSteps < 1 || last < first)
    throw std::invalid_argument("basisOnGrid: expected N >= 1, r >= 0, dt >= one step");
  const Eigen::Index N = shape.N;
  // y_d on the extended grid m = first - N s .. last + (N-1) s covers every shifted copy.
  const Eigen::Index lo = first - N * dtSteps;
  const Eigen::Index hi = last + (N - 1) * dtSteps;
  const Eigen::MatrixXd extended = referenceOnGrid(reference, step, lo, hi, 0);
  const Eigen::MatrixXd derivatives = referenceOnGrid(reference, step, first, last, shape.r);

  // Filled column by column (the matrix is column-major): entry i at t_k is extended sample
  // k - d_i s, i.e. for the advance-first order, (k + (N-1) s - i s) - lo.
  Eigen::MatrixXd basis(shape.size(), last - first + 1);
  const Eigen::Index shifts = 2 * shape.N;
  for (Eigen::Index k = first; k <= last; ++k) {
    const double* newest = extended.data() + (k + (N - 1) * dtSteps - lo);
    double* column = basis.col(k - first).data();
    for (Eigen::Index i = 0; i < shifts; ++i) column[i] = newest[-i * dtSteps];
    for (int order = 1; order <= shape.r; ++order) column[shifts + order - 1] = derivatives(order, k - first);
  }
  return basis;
}

Eigen::MatrixXd basisOnSamples(const Eigen::Ref<const Eigen::MatrixXd>& samples, const OperatorShape& shape,
                               Eigen::Index dtSteps, Eigen::Index first, Eigen::Index last) {
  if (shape.N < 1 || shape.r < 0 || dtSteps < 1 || last < first || samples.cols() < 1 || samples.rows() != shape.r + 1)
    throw std::invalid_argument("basisOnSamples: expected N >= 1, dt >= one step, y_d and its r derivatives at one sample or more");
  const Eigen::Index n = samples.cols();
  // y_d^(order) at grid index k, held beyond the samples (its derivatives are then zero).
  const auto held = [&](Eigen::Index k, int order) {
    if (k < 0) return order == 0 ? samples(0, 0) : 0.0;
    if (k >= n) return order == 0 ? samples(0, n - 1) : 0.0;
    return samples(order, k);
  };
  Eigen::MatrixXd basis(shape.size(), last - first + 1);
  for (Eigen::Index k = first; k <= last; ++k) {
    double* column = basis.col(k - first).data();
    for (int i = 0; i < 2 * shape.N; ++i) column[i] = held(k - shape.shiftOf(i) * dtSteps, 0);
    for (int order = 1; order <= shape.r; ++order) column[2 * shape.N + order - 1] = held(k, order);
  }
  return basis;
}

Eigen::RowVectorXd operatorInput(const Eigen::Ref<const Eigen::VectorXd>& K, const Eigen::Ref<const Eigen::MatrixXd>& basis) {
  if (K.size() != basis.rows()) throw std::invalid_argument("operatorInput: K and Phi differ in size");
  return K.transpose() * basis;  // Eq. (9)
}

}  // namespace koopinv
