// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file tracking.h
/// Output tracking with the identified operator (Eq. (9)) and its error metrics.
///
///     u_k = <K, Phi(t_k)>     on the grid, applied from x0 over the horizon
///     e_k = y_k - y_d(t_k)    measured error (y carries the output noise h)
///     c_k = C x_k - y_d(t_k)  noise-free error
///
/// Metrics over the evaluation window [t_a, t_b] on the simulation grid:
///
/// | name                  | definition                                              |
/// |-----------------------|---------------------------------------------------------|
/// | max_abs_error         | max |e_k|                                               |
/// | rms_error             | sqrt(mean e_k^2)                                        |
/// | clean_max_abs_error   | max |c_k|                                               |
/// | clean_rms_error       | sqrt(mean c_k^2)                                        |
/// | sample_max_abs_error  | max |e_k| over the identification sample times in the window (the paper's points; NaN when none lies in it) |
///
/// and of the input over the whole horizon, k = 0..horizonSteps, not the window: the input of a
/// non-minimum-phase inverse starts before y_d moves (the preview), and that part counts:
///
/// | name                  | definition                                              |
/// |-----------------------|---------------------------------------------------------|
/// | max_abs_u             | max |u_k|                                               |
/// | max_abs_du_dt         | max |u_(k+1) - u_k| / (t_(k+1) - t_k): the exact slope of the first-order-hold input between grid points (with a zero-order hold, the jump per step); NaN with one grid point |
///
/// Divergence is an outcome: when a value turns non-finite, or |u| or |y| exceeds the bound,
/// the simulation stops there and the result carries the time; it has no metrics, the input's
/// included (its input is the divergence: the series show it up to there).

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "core/koopman_operator.h"
#include "core/plant.h"
#include "core/simulation.h"

namespace koopinv {

struct TrackingMetrics {
  double maxAbsError = 0.0;
  double rmsError = 0.0;
  double cleanMaxAbsError = 0.0;
  double cleanRmsError = 0.0;
  double sampleMaxAbsError = 0.0;
  /// NaN when not known: an entry stored before koopinv computed the input's metrics (the
  /// database holds no row for them).
  double maxAbsU = std::numeric_limits<double>::quiet_NaN();
  double maxAbsDuDt = std::numeric_limits<double>::quiet_NaN();
};

/// The metrics by name, in the order of the table above: the names used in the JSON output,
/// the run database and the reports.
struct MetricField {
  const char* name;
  double TrackingMetrics::*value;
};
inline constexpr std::array<MetricField, 7> kTrackingMetrics{{
    {"max_abs_error", &TrackingMetrics::maxAbsError},
    {"rms_error", &TrackingMetrics::rmsError},
    {"clean_max_abs_error", &TrackingMetrics::cleanMaxAbsError},
    {"clean_rms_error", &TrackingMetrics::cleanRmsError},
    {"sample_max_abs_error", &TrackingMetrics::sampleMaxAbsError},
    {"max_abs_u", &TrackingMetrics::maxAbsU},
    {"max_abs_du_dt", &TrackingMetrics::maxAbsDuDt},
}};

struct TrackingPlan {
  double step = 0.0;
  Eigen::Index horizonSteps = 0;            ///< the last grid index: grid 0..horizonSteps
  Eigen::Index dtSteps = 0;                 ///< dt / step
  Eigen::Index windowBegin = 0, windowEnd = 0;  ///< grid indices, inclusive
  std::vector<Eigen::Index> sampleSteps;    ///< identification sample times (grid indices)
  Disturbance disturbance;
  double divergenceBound = 1e6;             ///< relative to max |y_d| over the horizon
  Hold hold = Hold::foh;
};

/// The simulated tracking run. Series are 1 x (number of grid points simulated): when the
/// run diverged they end at the last good point.
struct Tracking {
  Eigen::RowVectorXd t, yd, u, y, yClean;
  bool diverged = false;
  double divergedAt = 0.0;                  ///< time of the first bad value
  std::optional<TrackingMetrics> metrics;   ///< absent when diverged
};

/// The series of a Tracking by name: t, y_d (desired), u, y (measured), y_clean (C x).
struct SeriesField {
  const char* name;
  Eigen::RowVectorXd Tracking::*values;
};
inline constexpr std::array<SeriesField, 5> kTrackingSeries{{
    {"t", &Tracking::t},
    {"y_d", &Tracking::yd},
    {"u", &Tracking::u},
    {"y", &Tracking::y},
    {"y_clean", &Tracking::yClean},
}};

/// Applies u = <K, Phi> (Eq. (9)) to the plant from x0 over the plan's horizon.
///
/// @param plant, discretisation  the plant and discretise(plant, plan.step, plan.hold)
/// @param reference  y_d, against which the errors are measured
/// @param basis      basisOnGrid(reference, shape, ...) over at least 0..plan.horizonSteps
/// @param K          the operator, one entry per row of `basis`
/// @param plan       the grid, window, sample times, disturbance and divergence bound
/// @param stream     the disturbance stream, (seed, tracking, 0, q) for test reference q
Tracking trackReference(const Plant& plant, const Discretisation& discretisation,
                        const Reference& reference, const Eigen::Ref<const Eigen::MatrixXd>& basis,
                        const Eigen::Ref<const Eigen::VectorXd>& K, const TrackingPlan& plan, std::uint64_t stream);

/// Applies the given input u (1 x at least horizonSteps + 1) to the plant: the common part of
/// every method (the operator's input, or a model-based baseline's). The parameters are those
/// of trackReference.
Tracking trackInput(const Plant& plant, const Discretisation& discretisation,
                    const Reference& reference, const Eigen::Ref<const Eigen::RowVectorXd>& u,
                    const TrackingPlan& plan, std::uint64_t stream);

/// The same with y_d on the grid 0..plan.horizonSteps given (`desired`: the reference's values
/// as referenceOnGrid gives them), for a caller that has evaluated the reference already.
Tracking trackInput(const Plant& plant, const Discretisation& discretisation,
                    const Eigen::Ref<const Eigen::RowVectorXd>& desired, const Eigen::Ref<const Eigen::RowVectorXd>& u,
                    const TrackingPlan& plan, std::uint64_t stream);

/// The metrics of the tables above from series on the grid: the errors on the window, the input's
/// over every point of tracking.t and tracking.u.
TrackingMetrics trackingMetrics(const Tracking& tracking, Eigen::Index windowBegin,
                                Eigen::Index windowEnd,
                                const std::vector<Eigen::Index>& sampleSteps);

}  // namespace koopinv
