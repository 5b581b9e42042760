// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>


namespace koopinv {

Tracking trackReference(const Plant& plant, const Discretisation& disc,
                        const Reference& reference, const Eigen::Ref<const Eigen::MatrixXd>& basis,
                        const Eigen::Ref<const Eigen::VectorXd>& K, const TrackingPlan& plan, std::uint64_t stream) {
  const Eigen::Index steps = plan.horizonSteps;
  if (basis.cols() <= steps) throw std::invalid_argument("trackReference: the basis is shorter than the horizon");
  const Eigen::RowVectorXd u = operatorInput(K, basis.leftCols(steps + 1));  // 1 x (horizonSteps + 1), Eq. (9)
  return trackInput(plant, disc, reference, u, plan, stream);
}

Tracking trackInput(const Plant& plant, const Discretisation& disc, const Reference& reference,
                    const Eigen::Ref<const Eigen::RowVectorXd>& input, const TrackingPlan& plan,
                    std::uint64_t stream) {
  if (plan.horizonSteps < 0) throw std::invalid_argument("trackInput: negative horizon");
  return trackInput(plant, disc, Eigen::RowVectorXd(referenceOnGrid(reference, plan.step, 0, plan.horizonSteps, 0)),
                    input, plan, stream);
}

Tracking trackInput(const Plant& plant, const Discretisation& disc, const Eigen::Ref<const Eigen::RowVectorXd>& desired,
                    const Eigen::Ref<const Eigen::RowVectorXd>& input, const TrackingPlan& plan,
                    std::uint64_t stream) {
  const Eigen::Index steps = plan.horizonSteps;
  if (input.size() <= steps) throw std::invalid_argument("trackInput: the input is shorter than the horizon");
  if (desired.size() != steps + 1) throw std::invalid_argument("trackInput: y_d does not cover the horizon");
  if (disc.hold != plan.hold || disc.step != plan.step)
    throw std::invalid_argument("trackInput: the discretisation does not match the plan");
  const Eigen::RowVectorXd u = input.head(steps + 1);

  Eigen::RowVectorXd t(steps + 1);
  for (Eigen::Index k = 0; k <= steps; ++k) t(k) = static_cast<double>(k) * plan.step;
  const Eigen::RowVectorXd& yd = desired;
  const double scale = yd.cwiseAbs().maxCoeff();

  const BatchResult sim = simulateInput(plant, disc, u, plan.disturbance, stream,
                                        plan.divergenceBound * (scale > 0.0 ? scale : 1.0));

  Tracking tracking;
  const Eigen::Index length = sim.diverged ? sim.divergedAt : steps + 1;
  tracking.t = t.head(length);
  tracking.yd = yd.head(length);
  tracking.u = u.head(length);
  tracking.y = sim.measured.row(0).head(length);
  tracking.yClean = sim.clean.row(0).head(length);
  tracking.diverged = sim.diverged;
  if (sim.diverged) {
    tracking.divergedAt = t(sim.divergedAt);
  } else {
    tracking.metrics = trackingMetrics(tracking, plan.windowBegin, plan.windowEnd, plan.sampleSteps);
  }
  return tracking;
}

TrackingMetrics trackingMetrics(const Tracking& tracking, Eigen::Index windowBegin,
                                Eigen::Index windowEnd,
                                const std::vector<Eigen::Index>& sampleSteps) {
  const Eigen::Index last = std::min<Eigen::Index>(windowEnd, tracking.y.size() - 1);
  if (windowBegin < 0 || windowBegin > last)
    throw std::invalid_argument("trackingMetrics: the window holds no grid point");
  const Eigen::Index count = last - windowBegin + 1;
  const Eigen::RowVectorXd e =
      tracking.y.segment(windowBegin, count) - tracking.yd.segment(windowBegin, count);
  const Eigen::RowVectorXd c =
      tracking.yClean.segment(windowBegin, count) - tracking.yd.segment(windowBegin, count);
  TrackingMetrics m;
  m.maxAbsError = e.cwiseAbs().maxCoeff();
  m.rmsError = std::sqrt(e.squaredNorm() / static_cast<double>(count));
  m.cleanMaxAbsError = c.cwiseAbs().maxCoeff();
  m.cleanRmsError = std::sqrt(c.squaredNorm() / static_cast<double>(count));
  // NaN when no sample time lies in the window: the metric does not apply.
  m.sampleMaxAbsError = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Index k : sampleSteps) {
    if (k < windowBegin || k > last) continue;
    const double error = std::abs(tracking.y(k) - tracking.yd(k));
    if (!(m.sampleMaxAbsError >= error)) m.sampleMaxAbsError = error;
  }
  // The input over the whole horizon (the preview before y_d moves included). With one grid
  // point the slope does not apply (NaN, the default).
  const Eigen::Index points = std::min(tracking.u.size(), tracking.t.size());
  if (points > 0) m.maxAbsU = tracking.u.head(points).cwiseAbs().maxCoeff();
  if (points > 1) {
    m.maxAbsDuDt = 0.0;
    for (Eigen::Index k = 0; k + 1 < points; ++k)
      m.maxAbsDuDt = std::max(m.maxAbsDuDt, std::abs(tracking.u(k + 1) - tracking.u(k)) / (tracking.t(k + 1) - tracking.t(k)));
  }
  return m;
}

}  // namespace koopinv
