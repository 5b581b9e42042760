// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include <Eigen/SVD>

#include "core/number_text.h"
#include "core/operator_fit.h"
#include "core/plant.h"

namespace koopinv {
namespace {

/// A number as the messages print it: 4 significant digits.
std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

/// The training reference's basis at the sample times, from y_d at exactly the grid points it
/// reads (a sample's shifted copies and its derivatives), each evaluated once.
Eigen::MatrixXd trainingBasisAtSamples(const Reference& training, const ExperimentPlan& plan) {
  std::map<std::pair<Eigen::Index, int>, double> cache;
  const auto yd = [&](Eigen::Index k, int order) {
    const auto [it, fresh] = cache.try_emplace({k, order}, 0.0);
    if (fresh) it->second = referenceValue(training, static_cast<double>(k) * plan.step, order);
    return it->second;
  };
  return basisAt(plan.shape, plan.dtSteps, plan.sampleSteps, yd);
}

/// The slowest decay rate sigma = min -Re(lambda) of the plant's poles, and that pole; sigma <= 0
/// when a pole is not in the open left half plane.
std::pair<double, std::complex<double>> slowestPole(const Plant& plant) {
  const Eigen::VectorXcd poles = plant.A.eigenvalues();
  std::complex<double> slowest = poles.size() > 0 ? poles(0) : std::complex<double>(-1.0, 0.0);
  for (Eigen::Index i = 1; i < poles.size(); ++i)
    if (poles(i).real() > slowest.real()) slowest = poles(i);
  return {-slowest.real(), slowest};
}

/// Whether y_d and all its derivatives are zero at every time up to t: a plant at rest driven by
/// it has no start transient (it responds as if the input had always been zero before).
bool restsUntil(const Reference& reference, double t) {
  if (reference.kind == ReferenceKind::smooth_step) return reference.from == 0.0 && t <= reference.start;
  for (const SineComponent& c : reference.components)
    if (c.amplitude != 0.0) return false;
  return true;
}

/// An orthonormal basis of the column span of `basis`, its rank by the relative threshold.
Eigen::MatrixXd spanOf(const Eigen::MatrixXd& basis, double rankThreshold) {
  if (basis.size() == 0) return Eigen::MatrixXd(basis.rows(), 0);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(basis, Eigen::ComputeThinU);
  return svd.matrixU().leftCols(keptRank(svd.singularValues(), rankThreshold));
}

std::string field(const char* path, double value) { return std::string(path) + " = " + num(value); }

/// The disturbance-no-effect warnings of `path` (identification.disturbance or
/// tracking.disturbance): w with G = 0, and h with an output that is zero `where`.
void disturbanceWarnings(const char* path, const Disturbance& dist, const Plant* plant, bool zeroOutput, const char* where,
                         std::vector<Warning>& warnings) {
  if (plant && dist.w > 0.0 && plant->G.cwiseAbs().maxCoeff() == 0.0)
    warnings.push_back({"disturbance-no-effect",
                        field((std::string(path) + ".w").c_str(), dist.w) +
                            " does nothing: the plant's disturbance input G is zero. Give plant.G (for a transfer "
                            "function, \"input\" puts the disturbance at the input), or set w to 0"});
  if (dist.h > 0.0 && zeroOutput)
    warnings.push_back({"disturbance-no-effect", field((std::string(path) + ".h").c_str(), dist.h) +
                                                     " does nothing: the output noise is h |C x| xi, and the output is zero " +
                                                     where});
}

}  // namespace

IdentificationDiagnosis diagnoseIdentification(const Plant* plant, const Reference& training, const ExperimentPlan& plan,
                                               double rankThreshold, const Eigen::Ref<const Eigen::MatrixXd>& O,
                                               const OperatorFit& fit) {
  IdentificationDiagnosis d;
  const OperatorShape& shape = plan.shape;
  const double dt = static_cast<double>(plan.dtSteps) * plan.step;
  const double first = static_cast<double>(plan.sampleSteps.front()) * plan.step;
  const double last = static_cast<double>(plan.sampleSteps.back()) * plan.step;

  const Eigen::MatrixXd basis = trainingBasisAtSamples(training, plan);
  d.span = spanOf(basis, rankThreshold);
  d.basisRank = static_cast<int>(d.span.cols());
  const Eigen::RowVectorXd Od = desiredOutputs(training, plan);
  const double odNorm = Od.norm();
  d.relativeResidual = odNorm > 0.0 ? fit.residual / odNorm : 0.0;
  const bool noiseFree = !plan.disturbance.active();
  const bool zero = O.size() == 0 || O.cwiseAbs().maxCoeff() == 0.0;

  if (zero) {
    if (d.basisRank == 0) {
      d.warnings.push_back(
          {"outputs-zero",
           "O is zero and so is K: the training reference is zero at every time the basis reads at the sample "
           "times (" + num(first - shape.N * dt) + " .. " + num(last + (shape.N - 1) * dt) +
               " s, the samples and their shifts): it has not moved by then. Place the samples after it moves "
               "(identification.samples.first, count) or use a reference that moves earlier"});
    } else {
      d.warnings.push_back(
          {"outputs-zero",
           "O is zero and so is K: the plant's output is zero at every sample time although the training "
           "reference moves there; check the plant's C and B (plant) and the sample times (identification.samples)"});
    }
  } else if (fit.rank < d.basisRank && fit.directions.rows() == basis.rows()) {
    // Directions of the basis that O does not show, weighted by the basis's energy in them: the
    // weak tail a low-pass plant pushes below tau carries almost none and is not warned about.
    const double total = basis.squaredNorm();
    const double shown = (fit.directions.transpose() * basis).squaredNorm();
    d.missing = total > 0.0 ? std::sqrt(std::max(0.0, 1.0 - shown / total)) : 0.0;
    if (d.missing > DiagnosticThresholds::missing)
      d.warnings.push_back(
          {"rank-below-basis",
           "O has rank " + std::to_string(fit.rank) + ", below the rank " + std::to_string(d.basisRank) +
               " of the training reference's basis at the sample times (identification.rank_threshold = " +
               num(rankThreshold) + "), and " + num(100.0 * d.missing) +
               "% of that basis lies in directions O does not show (warned above " +
               num(100.0 * DiagnosticThresholds::missing) +
               "%): K is undetermined there. Take the samples after the start transient and where the "
               "reference moves (identification.samples), or lower identification.rank_threshold"});
  }
  if (!zero && noiseFree && d.relativeResidual > DiagnosticThresholds::residual) {
    d.warnings.push_back(
        {"large-residual",
         "the fit leaves a relative residual ||O_d - K^T O|| / ||O_d|| = " + num(d.relativeResidual) +
             " on noise-free data (warned above " + num(DiagnosticThresholds::residual) +
             "): no K reproduces y_d at the sample times, so the tracking error at them is of that order. "
             "More shifts (operator.N), a longer preview (operator.dt), or samples after the start transient"});
  }
  if (plant) {
    const auto [sigma, pole] = slowestPole(*plant);
    const bool shifted = plan.design == Design::shifted;
    const double earliest = shifted ? first - shape.N * dt : first;
    // The experiments start at rest when x0 = 0 and their inputs (the advanced copies of y_d at
    // t = 0, or y_d itself for the shifted design) have not moved yet: no start transient.
    const bool atRest = plant->x0.cwiseAbs().maxCoeff() == 0.0 &&
                        restsUntil(training, shifted ? 0.0 : (shape.N - 1) * dt);
    if (sigma > 0.0 && !atRest) {
      d.transient = std::exp(-sigma * std::max(0.0, earliest));
      if (d.transient > DiagnosticThresholds::transient) {
        const double wait = std::log(1.0 / DiagnosticThresholds::transient) / sigma;
        const std::string change =
            shifted ? "make t_1 - N dt at least " + num(wait) + " s (identification.samples.first >= " +
                          num(wait + shape.N * dt) + ", identification.settle >= " + num(wait) + ")"
                    : "start the samples at t >= " + num(wait) + " s (identification.samples.first)";
        d.warnings.push_back(
            {"samples-in-transient",
             "the earliest reading, t = " + num(earliest) + " s, lies inside the plant's start transient: its "
                 "slowest pole " + complexText(pole) + " decays as e^(-" + num(sigma) + " t), still " +
                 num(d.transient) + " of its start there (warned above " + num(DiagnosticThresholds::transient) +
                 "), and O holds it as if it were the steady response; " + change});
      }
    }
  }
  disturbanceWarnings("identification.disturbance", plan.disturbance, plant, zero, "at every sample time", d.warnings);
  return d;
}

std::vector<Eigen::Index> spreadSteps(Eigen::Index first, Eigen::Index last) {
  std::vector<Eigen::Index> steps;
  if (last < first) return steps;
  const Eigen::Index stride = (last - first + kDiagnosisPoints) / kDiagnosisPoints;  // ceil(count / points)
  for (Eigen::Index k = first; k <= last; k += stride) steps.push_back(k);
  return steps;
}

Eigen::MatrixXd trainingSpan(const Reference& training, const ExperimentPlan& plan, double rankThreshold) {
  return spanOf(trainingBasisAtSamples(training, plan), rankThreshold);
}

std::optional<Warning> outsideTraining(const Eigen::Ref<const Eigen::MatrixXd>& span, const Eigen::Ref<const Eigen::MatrixXd>& phi,
                                       double* measure) {
  const double total = phi.squaredNorm();
  const double inside = span.cols() > 0 && span.rows() == phi.rows() ? (span.transpose() * phi).squaredNorm() : 0.0;
  const double outside = total > 0.0 ? std::sqrt(std::max(0.0, 1.0 - inside / total)) : 0.0;
  if (measure) *measure = outside;
  if (!(outside > DiagnosticThresholds::outside)) return std::nullopt;
  return Warning{"outside-training",
                 "the reference lies outside what the operator was trained on: " + num(100.0 * outside) +
                     "% of its basis is outside the span of the training reference's basis at the sample times "
                     "(warned above " + num(100.0 * DiagnosticThresholds::outside) +
                     "%), where K was never fitted. Train on a reference rich enough for it (identification.reference, "
                     "e.g. a schroeder-multisine over the band it needs)"};
}

EntryDiagnosis diagnoseEntry(const ExperimentPlan& plan, const OperatorFit& fit,
                             const IdentificationDiagnosis& identification, const GridReference& values,
                             Eigen::Index windowBegin, Eigen::Index windowEnd) {
  EntryDiagnosis d;
  if (fit.K.size() == 0 || windowEnd < windowBegin) return d;
  // Phi_test on the window, at most kDiagnosisPoints grid points evenly spread: the basis is as
  // smooth as the reference, and the measures are RMS over the window.
  const std::vector<Eigen::Index> steps = spreadSteps(windowBegin, windowEnd);
  const Eigen::MatrixXd& v = values.values;
  const Eigen::MatrixXd phi = basisAt(plan.shape, plan.dtSteps, steps, [&](Eigen::Index k, int order) {
    return v(order, k - values.lo);
  });
  const double points = static_cast<double>(steps.size());
  const double total = phi.squaredNorm();
  if (!(total > 0.0)) return d;

  std::optional<Warning> outside = outsideTraining(identification.span, phi, &d.outside);
  d.inputRms = (fit.K.transpose() * phi).norm() / std::sqrt(points);

  // The error a relative perturbation of O of the residual's size puts into u through each kept
  // direction: ||r|| times its gain (1 / s_i, or the ridge filter s_i / (s_i^2 + lambda s_1^2))
  // times the RMS of the test basis along it.
  const Eigen::Index kept = fit.directions.cols();
  const double s1 = fit.singularValues.size() > 0 ? fit.singularValues(0) : 0.0;
  double sum = 0.0;
  if (kept > 0) {
    const Eigen::MatrixXd along = fit.directions.transpose() * phi;  // k x points
    for (Eigen::Index i = 0; i < kept; ++i) {
      const double s = fit.singularValues(i);
      const double gain = s / (s * s + fit.lambda * s1 * s1);
      const double a = along.row(i).norm() / std::sqrt(points);
      sum += (gain * a) * (gain * a);
    }
  }
  d.predictedError = fit.residual * std::sqrt(sum);

  if (outside) d.warnings.push_back(std::move(*outside));
  if (d.inputRms > 0.0 && d.predictedError > DiagnosticThresholds::illDetermined * d.inputRms) {
    d.warnings.push_back(
        {"ill-determined",
         "K's coefficients are ill-determined for this reference: the weak singular directions of O it uses "
         "(down to s = " + num(fit.singularValues(kept - 1)) + ", s_1 = " + num(s1) + ") amplify the fit's residual " +
             num(fit.residual) + " into a predicted input error of " + num(d.predictedError) + ", " +
             num(d.predictedError / d.inputRms) + " of RMS(u) (warned above " +
             num(DiagnosticThresholds::illDetermined) +
             "). Raise identification.rank_threshold, use ridge (identification.regularisation), or a coarser "
             "operator.dt"});
  }
  return d;
}

std::vector<Warning> trackingDisturbanceWarnings(const Plant& plant, const Disturbance& dist,
                                                 const Eigen::Ref<const Eigen::RowVectorXd>& yClean) {
  std::vector<Warning> warnings;
  disturbanceWarnings("tracking.disturbance", dist, &plant, yClean.size() == 0 || yClean.cwiseAbs().maxCoeff() == 0.0,
                      "over the horizon", warnings);
  return warnings;
}

}  // namespace koopinv
