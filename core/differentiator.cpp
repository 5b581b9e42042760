// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/differentiator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace koopinv {

std::vector<double> savitzkyGolayWeights(int order, int degree, int halfWidth) {
  if (order < 0 || degree < order || 2 * halfWidth + 1 <= degree)
    throw std::invalid_argument("savitzkyGolayWeights: expected 0 <= order <= degree < 2 halfWidth + 1");
  const int n = 2 * halfWidth + 1;
  Eigen::MatrixXd V(n, degree + 1);
  for (int o = -halfWidth; o <= halfWidth; ++o)
    for (int j = 0; j <= degree; ++j) V(o + halfWidth, j) = std::pow(static_cast<double>(o), j);
  // V^+ = (row `order` of the least-squares solution operator): solve V c = e_k for each k.
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> decomposition(V);
  const Eigen::MatrixXd pseudoInverse = decomposition.solve(Eigen::MatrixXd::Identity(n, n));
  double factorial = 1.0;
  for (int i = 2; i <= order; ++i) factorial *= i;
  std::vector<double> weights(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) weights[static_cast<std::size_t>(k)] = factorial * pseudoInverse(order, k);
  return weights;
}

Eigen::MatrixXd smoothedDerivatives(const Eigen::RowVectorXd& y, double step, int maxOrder,
                                    int degree, int halfWidth) {
  if (!(step > 0.0) || y.size() == 0) throw std::invalid_argument("smoothedDerivatives: expected samples and a positive step");
  const Eigen::Index n = y.size();
  Eigen::MatrixXd result(maxOrder + 1, n);
  result.row(0) = y;
  for (int order = 1; order <= maxOrder; ++order) {
    const std::vector<double> w = savitzkyGolayWeights(order, degree, halfWidth);
    const double scale = std::pow(step, order);
    for (Eigen::Index k = 0; k < n; ++k) {
      double sum = 0.0;
      for (int o = -halfWidth; o <= halfWidth; ++o) {
        const Eigen::Index at = std::clamp<Eigen::Index>(k + o, 0, n - 1);  // held beyond the ends
        sum += w[static_cast<std::size_t>(o + halfWidth)] * y(at);
      }
      result(order, k) = sum / scale;
    }
  }
  return result;
}

}  // namespace koopinv
