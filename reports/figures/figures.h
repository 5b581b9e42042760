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
/// | inputFigure             | u against t over the whole horizon, the start of y_d marked, the window shaded | Eq. (9) |
/// | referenceInputFigure    | u of every case on one test reference, the start of y_d marked | generalisation |
///
/// Entries (case, test reference) that diverged are drawn up to their divergence and marked.

#include "core/regularisation.h"
#include "reports/base/figure_views.h"

class QCustomPlot;

namespace koopinv::reports {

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
/// The input u an entry applied (its stored series) against t over the whole horizon, the
/// evaluation window shaded; where y_d starts to move (referenceStart) a dashed vertical line,
/// so that the preview before it shows (the note at the top says what it marks); a diverged
/// entry ends at its divergence, marked. The range is inputRange over the stored u.
void inputFigure(QCustomPlot& plot, const CaseView& view);
/// u of every entry on one test reference, the start of y_d marked; the range is inputRange over
/// the entries that did not diverge (a diverging input leaves it, clipped).
void referenceInputFigure(QCustomPlot& plot, const ReferenceView& view);
/// The error against M on log-log axes, a colour per level: the median over the runs, their
/// quartiles as a band, and 1/sqrt(M) through each level's first median.
void repetitionSweepFigure(QCustomPlot& plot, const RepetitionSweepView& view);

}  // namespace koopinv::reports
