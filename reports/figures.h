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
/// | referenceTrackingFigure | y_d and C x of every case on one test reference  | generalisation |
/// | referenceErrorFigure    | abs(C x - y_d) (log) of every case on one test reference, window | generalisation |
/// | regularisationFigure    | the ridge criterion against lambda; residual against norm of K (L-curve) | regularisation.h |
/// | repetitionSweepFigure   | error against M (log-log) per noise level: median and quartiles over seeds, 1/sqrt(M) | Theorem 2 |
///
/// Entries (case, test reference) that diverged are drawn up to their divergence and marked.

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

/// The entries of one run on one test reference, one per case, in the run's order.
struct ReferenceView {
  QString reference;              ///< the test reference's label
  std::vector<CaseView> entries;  ///< labelled by their case (CaseResult::caseLabel)
  std::vector<int> colours;       ///< per entry, the case's position among the run's cases
};

/// Per test reference of a run's entries (in the order they first appear), the entries on it
/// whose series were kept; empty when no entry carries a test reference.
std::vector<ReferenceView> referenceViewsOf(const std::vector<CaseView>& entries);

/// One noise level of a sweep over the repetitions M: the error of each M over the seeds.
struct RepetitionLevel {
  QString label;                           ///< the case part of the labels ("5%" of "5% M=1")
  std::vector<int> M;                      ///< increasing
  std::vector<std::vector<double>> error;  ///< per M, one per run that did not diverge
  std::vector<double> median;              ///< per M; NaN when every run diverged
  std::vector<double> lower, upper;        ///< per M, the quartiles; NaN when every run diverged
  int diverged = 0;                        ///< entries left out, over all M
  std::vector<std::vector<CaseView>> entries;  ///< per M, the entry of every run, diverged ones too
};

/// Theorem 2 over noise levels: a study whose cases are labelled "<level> M=<M>" (or
/// "<level> repetitions=<M>", as a sweep over identification.repetitions names them), over
/// every run of the study.
struct RepetitionSweepView {
  CaseView first;  ///< for the caption
  int runs = 0;    ///< the seeds
  QString metric;  ///< what is plotted, with the metric's name
  std::vector<RepetitionLevel> levels;  ///< in the order of the study
};

/// The repetition sweep of `cases` (every case of every run of one study), or nothing when a
/// label is not of that form or no level has two values of M. The error is clean_rms_error.
std::optional<RepetitionSweepView> repetitionSweepOf(const std::vector<CaseView>& cases);

/// The least-squares slope of log median error against log M (Theorem 2: -1/2); NaN with fewer
/// than two finite medians.
double repetitionSlope(const RepetitionLevel& level);

/// The q-quantile of `values` (not empty), linearly interpolated between order statistics: the
/// medians and quartiles over seeds of the figures and tables.
double quantile(std::vector<double> values, double q);

/// "paper-disturbed, run 12 (seed 1)"
QString runCaption(const CaseView& view);

/// Two significant digits, in powers of ten outside 0.01 to 999: "1.3e-4", "0.082", "12"; the
/// numbers of legends and tables.
QString shortNumber(double value);

void trackingFigure(QCustomPlot& plot, const CaseView& view);
/// `bound` is the paper's claim, drawn as +-bound (0.05 max |y_d| for Figure 2).
void errorFigure(QCustomPlot& plot, const CaseView& view, double bound);
void monteCarloFigure(QCustomPlot& plot, const MonteCarloView& view);
void diagnosticsFigure(QCustomPlot& plot, const CaseView& view);
/// The error over (N, dt) as a colour map (log scale), and against the preview N dt with the
/// e^(-N dt) of Theorem 1 for comparison.
void sweepFigure(QCustomPlot& plot, const SweepView& view);
/// y_d and the noise-free output C x of every entry on the reference, the y axis clipped to a
/// range around y_d; a diverged entry ends at its divergence, marked.
void referenceTrackingFigure(QCustomPlot& plot, const ReferenceView& view);
/// abs(C x - y_d) of every entry on a log axis against t, the evaluation window shaded.
void referenceErrorFigure(QCustomPlot& plot, const ReferenceView& view);
/// A ridge fit's path (fit.path): left, the criterion against lambda (log-log), right the
/// L-curve (the residual against the norm of K_lambda), each with the chosen lambda marked.
/// `choice` is the rule that chose lambda (for fixed, the criterion drawn is GCV).
void regularisationFigure(QCustomPlot& plot, const CaseView& view, LambdaChoice choice);
/// The error against M on log-log axes, a colour per level: the median over the runs, their
/// quartiles as a band, and 1/sqrt(M) through each level's first median.
void repetitionSweepFigure(QCustomPlot& plot, const RepetitionSweepView& view);

}  // namespace koopinv::reports
