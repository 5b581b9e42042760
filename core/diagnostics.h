// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file diagnostics.h
/// Warnings about results that look fine and may be wrong: computed with every case, stored
/// with it, and each saying what to change. docs/diagnostics.md lists them with the reasoning
/// behind every threshold.
///
/// Of the identification (once per case, the operator method):
///
///     outputs-zero            max |O| = 0: nothing was measured at the sample times
///     rank-below-basis        rank(O) < rank(Phi_train(t_j)) (both with the case's tau) and
///                             more than 5% of Phi_train(t_j) (Frobenius) outside O's kept left
///                             singular directions: the experiments miss directions the training
///                             reference has (the paper's rank 2 on one sinusoid is the basis's
///                             rank too)
///     large-residual          noise-free data and ||O_d - K^T O|| / ||O_d|| > 1e-2
///     samples-in-transient    e^(-sigma t_e) > 1e-6: the earliest reading t_e (t_1, or t_1 - N dt
///                             for the shifted design) inside the start transient of the
///                             slowest pole -sigma of the simulated plant (none when the plant
///                             starts at rest: x0 = 0 and the inputs have not moved at t = 0)
///     disturbance-no-effect   w > 0 with G = 0; h > 0 with a zero output
///
/// Of each test reference (the operator's K applied to it):
///
///     outside-training        the part of the test basis Phi_test(t), t in the window, outside
///                             the span of the training basis at the sample times:
///                             sqrt(1 - ||P Phi_test||^2 / ||Phi_test||^2) > 0.05 (P the projector on
///                             that span, rank by tau)
///     ill-determined          the input error the weakly determined coefficients predict: for
///                             the kept singular directions u_i of O (K = sum c_i u_i),
///                             e = ||O_d - K^T O|| sqrt(sum_i a_i^2 / s_i^2) with a_i the RMS of
///                             u_i^T Phi_test(t) over the window; warns when e > RMS(u): the data do not determine the input
///
/// The measures behind the warnings are returned as well (Diagnosis), for tests and reports.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/identification.h"
#include "core/koopman_operator.h"
#include "core/operator_fit.h"
#include "core/plant.h"
#include "core/reference.h"
#include "core/simulation.h"
#include "core/warning.h"

namespace koopinv {

/// The thresholds of the warnings (docs/diagnostics.md says why each).
struct DiagnosticThresholds {
  static constexpr double residual = 1e-2;    ///< relative residual on noise-free data
  static constexpr double missing = 0.05;     ///< relative part of Phi_train(t_j) outside O's kept directions
  static constexpr double transient = 1e-6;   ///< e^(-sigma t_e) at the earliest reading
  static constexpr double outside = 0.05;     ///< relative part of Phi_test outside the training span
  static constexpr double illDetermined = 1.0;  ///< predicted input error over RMS(u)
};

/// What the identification leaves for the test references' diagnosis, with its warnings.
struct IdentificationDiagnosis {
  std::vector<Warning> warnings;
  int basisRank = 0;          ///< rank of Phi_train(t_j) with the case's tau
  Eigen::MatrixXd span;       ///< p x basisRank, orthonormal: the span of Phi_train(t_j)
  double relativeResidual = 0.0;  ///< ||O_d - K^T O|| / ||O_d|| (0 when O_d = 0)
  double missing = 0.0;       ///< relative part of Phi_train(t_j) outside O's kept directions
  double transient = 0.0;     ///< e^(-sigma t_e); 0 when not computed (no plant)
};

/// The warnings of a case's identification: `training` its training reference, `O` the averaged
/// output matrix K was fitted from (the plan's rows and samples) with the case's rank threshold.
/// `plant` is the simulated plant, or nullptr for measured data (koopinv identify), which skips
/// the warnings that read the plant.
IdentificationDiagnosis diagnoseIdentification(const Plant* plant, const Reference& training, const ExperimentPlan& plan,
                                               double rankThreshold, const Eigen::Ref<const Eigen::MatrixXd>& O,
                                               const OperatorFit& fit);

/// The most points of a window (or of a trajectory) the test basis is measured at.
inline constexpr Eigen::Index kDiagnosisPoints = 400;

/// The grid indices first..last, every one up to kDiagnosisPoints of them, else evenly spread
/// with one stride so that there are at most kDiagnosisPoints.
std::vector<Eigen::Index> spreadSteps(Eigen::Index first, Eigen::Index last);

/// The span of the training reference's basis at the plan's sample times: an orthonormal
/// p x rank basis, rank by the relative threshold (IdentificationDiagnosis::span).
Eigen::MatrixXd trainingSpan(const Reference& training, const ExperimentPlan& plan, double rankThreshold);

/// The outside-training warning for the basis `phi` (p x points, any points of a reference's
/// basis) against `span`; the measure into *measure when given.
std::optional<Warning> outsideTraining(const Eigen::Ref<const Eigen::MatrixXd>& span, const Eigen::Ref<const Eigen::MatrixXd>& phi,
                                       double* measure = nullptr);

/// The measures of one test reference (Diagnosis above).
struct EntryDiagnosis {
  std::vector<Warning> warnings;
  double outside = 0.0;          ///< relative part of Phi_test outside the training span
  double predictedError = 0.0;   ///< e of ill-determined
  double inputRms = 0.0;         ///< RMS(u) over the window
};

/// The warnings of one test reference: `values` = operatorReference(test reference, ...) over
/// the tracking grid, the window [windowBegin, windowEnd] in grid indices. For a baseline
/// (fit.K empty) only the tracking disturbance is checked.
EntryDiagnosis diagnoseEntry(const ExperimentPlan& plan, const OperatorFit& fit,
                             const IdentificationDiagnosis& identification, const GridReference& values,
                             Eigen::Index windowBegin, Eigen::Index windowEnd);

/// The tracking disturbance's warning (w with G = 0, h with a zero output), for every method;
/// `yClean` the tracking run's noise-free output.
std::vector<Warning> trackingDisturbanceWarnings(const Plant& plant, const Disturbance& tracking,
                                                 const Eigen::Ref<const Eigen::RowVectorXd>& yClean);

}  // namespace koopinv
