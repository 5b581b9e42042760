// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/regularisation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SVD>

#include "core/number_text.h"

namespace koopinv {

namespace {

constexpr int kGoldenIterations = 40;  // shrinks a grid bracket of 0.25 decades to 1e-9 decades

/// The thin SVD O = U S V^T (Eq. (29)) reduced to what the ridge filter needs. With
/// c = V_k^T O_d^T, rho_i = s_i / s_1 and the filter factors
///
///     f_i = rho_i^2 / (rho_i^2 + lambda),   e_i = 1 - f_i = lambda / (rho_i^2 + lambda),
///
/// the regularised operator is K = U_k a with a_i = f_i c_i / s_i, so
///
///     ||K||          = ||a||                                (U_k orthonormal)
///     O_d^T - O^T K  = (O_d^T - V_k c) + V_k diag(e) c      (two orthogonal parts)
///     ||residual||^2 = ||O_d^T - V_k c||^2 + sum_i (e_i c_i)^2.
///
/// The first part does not depend on lambda and is formed once as a vector, so neither the
/// residual nor the criteria suffer the cancellation of ||O_d||^2 - ||c||^2.
struct FilterBasis {
  Eigen::VectorXd singularValues;  ///< all of O's, decreasing
  int rank = 0;                    ///< kept: s_i > threshold s_1
  Eigen::MatrixXd U;               ///< p x rank, the kept left singular vectors
  Eigen::VectorXd s;               ///< rank, the kept singular values
  Eigen::VectorXd rho2;            ///< rank, (s_i / s_1)^2
  Eigen::VectorXd c;               ///< rank, V_k^T O_d^T
  double outside2 = 0.0;           ///< ||O_d^T - V_k c||^2: O_d outside the kept right vectors
  Eigen::Index samples = 0;        ///< J
};

FilterBasis filterBasis(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                        double relativeThreshold) {
  FilterBasis b;
  b.samples = O.cols();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(O, Eigen::ComputeThinU | Eigen::ComputeThinV);
  b.singularValues = svd.singularValues();
  const double s1 = b.singularValues.size() > 0 ? b.singularValues(0) : 0.0;
  b.rank = keptRank(b.singularValues, relativeThreshold);  // the rank rule of fitOperator
  b.U = svd.matrixU().leftCols(b.rank);
  b.s = b.singularValues.head(b.rank);
  b.rho2 = (b.s / s1).array().square().matrix();  // rank > 0 implies s1 > 0
  const Eigen::MatrixXd Vk = svd.matrixV().leftCols(b.rank);
  b.c = Vk.transpose() * Od.transpose();
  const Eigen::VectorXd outside = Od.transpose() - Vk * b.c;
  b.outside2 = outside.squaredNorm();
  return b;
}

// The factors are written so that rounding keeps them monotone in lambda (every operation is
// monotone in its argument): f_i does not increase and e_i does not decrease with lambda, so
// the path's ||K|| and residual are monotone to the last bit, not only up to round-off.
double filterFactor(double rho2, double lambda) { return 1.0 / (1.0 + lambda / rho2); }
double filterComplement(double rho2, double lambda) { return 1.0 / (1.0 + rho2 / lambda); }

/// a with K = U_k a: a_i = f_i c_i / s_i, i.e. s_i / (s_i^2 + lambda s_1^2) (v_i . O_d).
Eigen::VectorXd filteredCoefficients(const FilterBasis& b, double lambda) {
  Eigen::VectorXd a(b.rank);
  for (int i = 0; i < b.rank; ++i) a(i) = b.c(i) / b.s(i) * filterFactor(b.rho2(i), lambda);
  return a;
}

double residualSquared(const FilterBasis& b, double lambda) {
  double sum = b.outside2;
  for (int i = 0; i < b.rank; ++i) {
    const double projected = filterComplement(b.rho2(i), lambda) * b.c(i);
    sum += projected * projected;
  }
  return sum;
}

/// GCV(lambda) = J ||r||^2 / (J - trace H)^2, +inf where J <= trace H (no degrees of freedom
/// left; for lambda > 0 trace H < rank <= J, so this guards against round-off only).
double gcvCriterion(const FilterBasis& b, double lambda) {
  double traceH = 0.0;
  for (int i = 0; i < b.rank; ++i) traceH += filterFactor(b.rho2(i), lambda);
  const double J = static_cast<double>(b.samples);
  const double freedom = J - traceH;
  if (!(freedom > 0.0)) return std::numeric_limits<double>::infinity();
  return J * residualSquared(b, lambda) / (freedom * freedom);
}

/// The holdout split: the fit on the kept columns and, for the held-out columns,
/// W = U_k^T O_h, so that K^T O_h = a^T W without forming K.
struct Holdout {
  FilterBasis fitting;
  Eigen::MatrixXd W;           ///< rank x J_h
  Eigen::RowVectorXd heldOut;  ///< O_d on the held-out columns, 1 x J_h
};

Holdout holdoutSplit(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                     double relativeThreshold, int every) {
  const Eigen::Index J = O.cols();
  const Eigen::Index held = J / every;  // j = every - 1, 2 every - 1, ... (0-based)
  Eigen::MatrixXd Ofit(O.rows(), J - held), Oheld(O.rows(), held);
  Eigen::RowVectorXd OdFit(J - held), OdHeld(held);
  Eigen::Index nFit = 0, nHeld = 0;
  for (Eigen::Index j = 0; j < J; ++j) {
    if ((j + 1) % every == 0) {
      Oheld.col(nHeld) = O.col(j);
      OdHeld(nHeld++) = Od(j);
    } else {
      Ofit.col(nFit) = O.col(j);
      OdFit(nFit++) = Od(j);
    }
  }
  Holdout h;
  // The fitting columns get their own SVD; lambda is relative to their own s_1^2.
  h.fitting = filterBasis(Ofit, OdFit, relativeThreshold);
  h.W = h.fitting.U.transpose() * Oheld;
  h.heldOut = OdHeld;
  return h;
}

/// RMS of O_d - K_lambda^T O over the held-out columns.
double holdoutCriterion(const Holdout& h, double lambda) {
  const Eigen::VectorXd a = filteredCoefficients(h.fitting, lambda);
  const Eigen::RowVectorXd residual = h.heldOut - a.transpose() * h.W;
  return residual.norm() / std::sqrt(static_cast<double>(residual.size()));
}

/// log10 of grid point k of kPathPoints, from log10 kSmallestLambda to log10 kLargestLambda.
double gridExponent(int k) {
  const double lo = std::log10(kSmallestLambda), hi = std::log10(kLargestLambda);
  return lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(kPathPoints - 1);
}

double gridLambda(int k) {
  if (k == 0) return kSmallestLambda;  // the ends exactly, whatever pow rounds to
  if (k == kPathPoints - 1) return kLargestLambda;
  return std::pow(10.0, gridExponent(k));
}

double lambdaAt(double exponent) {
  return std::clamp(std::pow(10.0, exponent), kSmallestLambda, kLargestLambda);
}

/// The first grid minimum of `criterion`, refined by golden-section search in log10 lambda
/// between its grid neighbours; the refined point replaces the grid point only if it is
/// strictly better. A fixed number of iterations, so the result is a fixed function of the data.
template <class Criterion>
double chooseLambda(const std::vector<double>& gridCriterion, const Criterion& criterion) {
  int best = 0;
  for (int k = 1; k < kPathPoints; ++k)
    if (gridCriterion[static_cast<std::size_t>(k)] < gridCriterion[static_cast<std::size_t>(best)])
      best = k;
  double a = gridExponent(std::max(best - 1, 0));
  double b = gridExponent(std::min(best + 1, kPathPoints - 1));
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;  // 1 / golden ratio
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = criterion(lambdaAt(x1)), f2 = criterion(lambdaAt(x2));
  for (int iteration = 0; iteration < kGoldenIterations; ++iteration) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - ratio * (b - a);
      f1 = criterion(lambdaAt(x1));
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + ratio * (b - a);
      f2 = criterion(lambdaAt(x2));
    }
  }
  const double refined = f1 < f2 ? x1 : x2;
  const double refinedValue = std::min(f1, f2);
  return refinedValue < gridCriterion[static_cast<std::size_t>(best)] ? lambdaAt(refined)
                                                                      : gridLambda(best);
}

void validate(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od, double relativeThreshold,
              const RegularisationSpec& spec) {
  if (!spec.ridge)
    throw std::invalid_argument(
        "ridgeFit: ridge is false; the plain truncated SVD of Eq. (29) is fitOperator");
  if (O.cols() != Od.size())
    throw std::invalid_argument("ridgeFit: O has " + std::to_string(O.cols()) +
                                " samples and O_d " + std::to_string(Od.size()) +
                                "; expected the same number");
  if (O.rows() < 1 || O.cols() < 1)
    throw std::invalid_argument("ridgeFit: O is " + std::to_string(O.rows()) + " x " +
                                std::to_string(O.cols()) +
                                "; expected at least one row and one sample");
  if (!O.allFinite() || !Od.allFinite())
    throw std::invalid_argument("ridgeFit: O or O_d holds a value that is not finite");
  if (!(relativeThreshold > 0.0 && relativeThreshold < 1.0))
    throw std::invalid_argument("ridgeFit: relative threshold is " + numberText(relativeThreshold) +
                                "; expected a number in (0, 1)");
  switch (spec.choice) {
    case LambdaChoice::fixed:
      if (!(spec.lambda > 0.0) || !std::isfinite(spec.lambda))
        throw std::invalid_argument("ridgeFit: lambda is " + numberText(spec.lambda) +
                                    "; expected a finite number > 0 (relative to s_1^2)");
      break;
    case LambdaChoice::gcv:
      break;
    case LambdaChoice::holdout: {
      if (spec.holdoutEvery < 2)
        throw std::invalid_argument("ridgeFit: holdout_every is " +
                                    std::to_string(spec.holdoutEvery) +
                                    "; expected an integer >= 2");
      const Eigen::Index held = O.cols() / spec.holdoutEvery;
      const Eigen::Index fitting = O.cols() - held;
      if (fitting < 2 || held < 1)
        throw std::invalid_argument(
            "ridgeFit: holdout with holdout_every " + std::to_string(spec.holdoutEvery) +
            " on " + std::to_string(O.cols()) + " samples leaves " + std::to_string(fitting) +
            " for fitting and " + std::to_string(held) +
            " held out; expected at least 2 for fitting and 1 held out");
      break;
    }
  }
}

}  // namespace

const char* lambdaChoiceName(LambdaChoice choice) {
  switch (choice) {
    case LambdaChoice::fixed: return "fixed";
    case LambdaChoice::gcv: return "gcv";
    case LambdaChoice::holdout: return "holdout";
  }
  return "unknown";
}

OperatorFit ridgeFit(const Eigen::Ref<const Eigen::MatrixXd>& O, const Eigen::Ref<const Eigen::RowVectorXd>& Od,
                     double relativeThreshold, const RegularisationSpec& spec) {
  validate(O, Od, relativeThreshold, spec);
  const FilterBasis all = filterBasis(O, Od, relativeThreshold);

  OperatorFit fit;
  fit.threshold = relativeThreshold;
  fit.singularValues = all.singularValues;
  fit.rank = all.rank;

  RegularisationPath& path = fit.path;
  for (int k = 0; k < kPathPoints; ++k) {
    const double lambda = gridLambda(k);
    path.lambda.push_back(lambda);
    path.residual.push_back(std::sqrt(residualSquared(all, lambda)));
    path.norm.push_back(filteredCoefficients(all, lambda).norm());
  }

  if (spec.choice == LambdaChoice::holdout) {
    const Holdout split = holdoutSplit(O, Od, relativeThreshold, spec.holdoutEvery);
    // lambda is relative to the s_1^2 of all samples; the fit on the fitting samples alone has
    // its own s_1, so the same absolute ridge term lambda s_1^2 is lambda (s_1 / s_1,fit)^2 there.
    const double s1 = all.singularValues.size() > 0 ? all.singularValues(0) : 0.0;
    const double s1fit = split.fitting.singularValues.size() > 0 ? split.fitting.singularValues(0) : 0.0;
    const double scale = s1fit > 0.0 ? (s1 / s1fit) * (s1 / s1fit) : 1.0;
    const auto criterion = [&split, scale](double lambda) { return holdoutCriterion(split, lambda * scale); };
    for (const double lambda : path.lambda) path.criterion.push_back(criterion(lambda));
    fit.lambda = chooseLambda(path.criterion, criterion);
  } else {
    const auto criterion = [&all](double lambda) { return gcvCriterion(all, lambda); };
    for (const double lambda : path.lambda) path.criterion.push_back(criterion(lambda));
    fit.lambda = spec.choice == LambdaChoice::fixed ? spec.lambda
                                                    : chooseLambda(path.criterion, criterion);
  }

  // Eq. (28) with the ridge term: K = U_k diag(s_i / (s_i^2 + lambda s_1^2)) V_k^T O_d^T.
  fit.directions = all.U;
  fit.K = all.U * filteredCoefficients(all, fit.lambda);
  fit.residual = (Od - fit.K.transpose() * O).norm();
  return fit;
}

}  // namespace koopinv
