// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figures.h
/// One function per figure. Each draws into a QCustomPlot from stored results only (a report
/// never recomputes a study): the series, K and singular values of core's CaseResult, as the
/// app loaded them from the run database.
///
/// | figure | shows | after |
/// |---|---|---|
/// | trackingFigure   | y (thin), C x and y_d against t                          | the paper's Figure 1 |
/// | errorFigure      | y - y_d (top) and C x - y_d (bottom), window, the 0.05 bound | Figure 2 |
/// | monteCarloFigure | C x - y_d for each M; beside it the spread over seeds per M | Figure 3 |
/// | diagnosticsFigure| singular values of O (log) with the threshold; K against d | identification |
/// | sweepFigure      | the error over (N, dt), and against N dt                 | Theorem 1 |

#include <cstdint>
#include <optional>
#include <vector>

#include <QString>

#include "core/study.h"

class QCustomPlot;

namespace koopinv::reports {

/// One stored case as the figures see it. `result` is read only and outlives the view.
struct CaseView {
  QString study;
  std::int64_t runId = 0;
  std::uint64_t seed = 0;
  QString label;
  const CaseResult* result = nullptr;
  double windowBegin = 0.0, windowEnd = 0.0;
  int N = 0;
  double dt = 0.0;
  int repetitions = 1;  ///< M
};

/// The cases of one Monte Carlo figure: `curves` from one run (one per M), and `spread` the same
/// cases over several seeds (may be empty).
struct MonteCarloView {
  std::vector<CaseView> curves;
  std::vector<CaseView> spread;
};

/// A sweep over the operator's N and dt (Theorem 1): the error of each grid point.
struct SweepView {
  CaseView first;                 ///< for the caption
  std::vector<int> N;             ///< increasing
  std::vector<double> dt;         ///< increasing
  Eigen::MatrixXd error;          ///< dt.size() x N.size(); NaN where a point diverged or is missing
  QString metric;                 ///< e.g. "max |y - y_d|"
};

/// The sweep of a run whose cases vary N and dt, or nothing.
std::optional<SweepView> sweepOf(const std::vector<CaseView>& cases);

/// "paper-disturbed, run 12 (seed 1)"
QString runCaption(const CaseView& view);

void trackingFigure(QCustomPlot& plot, const CaseView& view);
/// `bound` is the paper's claim, drawn as +-bound (0.05 max |y_d| for Figure 2).
void errorFigure(QCustomPlot& plot, const CaseView& view, double bound);
void monteCarloFigure(QCustomPlot& plot, const MonteCarloView& view);
void diagnosticsFigure(QCustomPlot& plot, const CaseView& view);
/// The error over (N, dt) as a colour map (log scale), and against the preview N dt with the
/// e^(-N dt) of Theorem 1 for comparison.
void sweepFigure(QCustomPlot& plot, const SweepView& view);

}  // namespace koopinv::reports
