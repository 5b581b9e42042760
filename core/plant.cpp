// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/plant.h"

#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace koopinv {
namespace {

std::vector<std::complex<double>> sortedEigenvalues(const Eigen::MatrixXd& M) {
  std::vector<std::complex<double>> values;
  if (M.rows() == 0) return values;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(M, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) throw std::runtime_error("eigenvalue computation failed");
  for (Eigen::Index i = 0; i < M.rows(); ++i) values.push_back(solver.eigenvalues()(i));
  std::sort(values.begin(), values.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return values;
}

}  // namespace

Plant plantFromTransferFunction(const std::vector<double>& numerator,
                                const std::vector<double>& denominator) {
  if (denominator.size() < 2 || denominator.front() == 0.0)
    throw std::invalid_argument("denominator: expected degree >= 1 with a non-zero leading coefficient");
  if (numerator.empty() || numerator.front() == 0.0)
    throw std::invalid_argument("numerator: expected a non-zero leading coefficient");
  if (numerator.size() >= denominator.size())
    throw std::invalid_argument("numerator: expected a degree below the denominator's (strictly proper)");
  const Eigen::Index n = static_cast<Eigen::Index>(denominator.size()) - 1;
  const double lead = denominator.front();
  Plant plant;
  plant.A = Eigen::MatrixXd::Zero(n, n);
  plant.A.topRightCorner(n - 1, n - 1).setIdentity();
  // Last row: -a_0 ... -a_(n-1) of the monic denominator; denominator[n - i] multiplies s^i.
  for (Eigen::Index i = 0; i < n; ++i) plant.A(n - 1, i) = -denominator[n - i] / lead;
  plant.B = Eigen::VectorXd::Unit(n, n - 1);
  plant.C = Eigen::RowVectorXd::Zero(n);
  const Eigen::Index m = static_cast<Eigen::Index>(numerator.size()) - 1;
  for (Eigen::Index i = 0; i <= m; ++i) plant.C(i) = numerator[m - i] / lead;
  plant.G = Eigen::VectorXd::Zero(n);
  plant.x0 = Eigen::VectorXd::Zero(n);
  return plant;
}

PlantProperties analysePlant(const Plant& plant) {
  const Eigen::Index n = plant.order();
  PlantProperties p;
  p.poles = sortedEigenvalues(plant.A);

  // Relative degree: the first non-negligible Markov parameter C A^i B. "Negligible" is
  // relative to the scale ||C|| ||A||^i ||B|| of the product, so units do not matter.
  const double normA = std::max(plant.A.norm(), std::numeric_limits<double>::min());
  Eigen::VectorXd AiB = plant.B;
  double scale = plant.C.norm() * plant.B.norm();
  int r = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double markov = plant.C.dot(AiB);
    if (std::abs(markov) > 1e-10 * scale) {
      r = static_cast<int>(i) + 1;
      p.highFrequencyGain = markov;
      break;
    }
    AiB = plant.A * AiB;
    scale *= normA;
  }
  if (r == 0) throw std::invalid_argument("the transfer function C (sI - A)^-1 B is zero");
  p.relativeDegree = r;

  // Zeros: eigenvalues of A - B k^-1 C A^r on ker[C; CA; ...; CA^(r-1)] (see the header).
  if (r < n) {
    Eigen::MatrixXd observability(r, n);
    Eigen::RowVectorXd CAi = plant.C;
    for (int i = 0; i < r; ++i) {
      observability.row(i) = CAi;
      CAi = CAi * plant.A;
    }
    // CAi is now C A^r.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(observability, Eigen::ComputeFullV);
    const Eigen::MatrixXd Z = svd.matrixV().rightCols(n - r);
    const Eigen::MatrixXd zeroDynamics =
        plant.A - plant.B * (CAi / p.highFrequencyGain);
    p.zeros = sortedEigenvalues(Z.transpose() * zeroDynamics * Z);
  }

  Eigen::FullPivLU<Eigen::MatrixXd> lu(plant.A);
  p.dcGain = lu.isInvertible() ? -plant.C.dot(lu.solve(plant.B))
                                : std::numeric_limits<double>::infinity();
  return p;
}

AssumptionCheck checkAssumptions(const PlantProperties& properties, int givenRelativeDegree,
                                 double tolerance) {
  AssumptionCheck check;
  if (givenRelativeDegree != properties.relativeDegree) {
    std::ostringstream out;
    out << "expected " << properties.relativeDegree
        << " (the relative degree computed from the plant), got " << givenRelativeDegree;
    check.errors.push_back(out.str());
  }
  for (const auto& pole : properties.poles) {
    if (pole.real() >= -tolerance) {
      check.errors.push_back("expected all poles in the open left half plane (a stable plant), got a pole at " +
                             complexText(pole));
    }
  }
  bool nonMinimumPhase = false;
  for (const auto& zero : properties.zeros) {
    if (std::abs(zero.real()) <= tolerance) {
      check.errors.push_back("expected no zero on the imaginary axis, got a zero at " +
                             complexText(zero));
    } else if (zero.real() > 0.0) {
      nonMinimumPhase = true;
    }
  }
  if (!nonMinimumPhase) {
    check.warnings.push_back(
        "the plant has no right-half-plane zero: it is minimum phase, and a causal inverse "
        "would do; the method is not needed");
  }
  return check;
}

}  // namespace koopinv
