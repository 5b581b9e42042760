// SPDX-License-Identifier: GPL-3.0-or-later
// The figures of an identification: the singular values of O with the rank threshold and K
// by shift, and the ridge trade-off.

#include "reports/figures/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <qcustomplot.h>

#include "reports/figures/plot_helpers.h"
#include "reports/base/style.h"

namespace koopinv::reports {

using namespace plot;

void diagnosticsFigure(QCustomPlot& plot, const CaseView& view) {
  const Style& s = style();
  const OperatorFit& fit = view.result->fit;
  const std::vector<QCPAxisRect*> rects = layout(
      plot, QStringLiteral("Identification: %1, case %2").arg(runCaption(view), view.label), 2, false);

  QCPAxisRect* left = rects[0];
  QCPLegend* legend = legendIn(plot, left, Qt::AlignTop | Qt::AlignRight);
  const double cutoff = fit.threshold * (fit.singularValues.size() > 0 ? fit.singularValues(0) : 1.0);
  double smallest = cutoff;
  for (Eigen::Index i = 0; i < fit.singularValues.size(); ++i)
    if (fit.singularValues(i) > 0.0) smallest = std::min(smallest, fit.singularValues(i));
  // The axis ends a decade below the smallest positive value: what lies below it (exact zeros,
  // the round-off of a rank-deficient O) cannot be drawn on a log axis. Those values are marked
  // on the lower edge by a triangle pointing down, the curve through the others has a gap there.
  const double floor = smallest / 10.0;
  const double top = (fit.singularValues.size() ? fit.singularValues(0) : 1.0) * 100.0;
  const double edge = floor * std::pow(top / floor, 0.03);  // 3% of the axis above its lower end
  QVector<double> index, values, belowIndex, belowValues;
  for (Eigen::Index i = 0; i < fit.singularValues.size(); ++i) {
    index << static_cast<double>(i + 1);
    const bool below = !(fit.singularValues(i) >= floor);
    values << (below ? std::numeric_limits<double>::quiet_NaN() : fit.singularValues(i));
    if (below) {
      belowIndex << static_cast<double>(i + 1);
      belowValues << edge;
    }
  }
  QCPGraph* sv = line(plot, left, index, values, QPen(s.input, s.line), QStringLiteral("singular values of O"), legend);
  sv->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, s.input, Qt::white, 5));
  line(plot, left, {0.5, index.size() + 0.5}, {cutoff, cutoff}, QPen(s.bound, s.referenceLine, Qt::DashLine),
       QStringLiteral("threshold %1 x s1: rank %2").arg(fit.threshold).arg(fit.rank), legend);
  if (!belowIndex.isEmpty()) {
    QCPGraph* marks = line(plot, left, belowIndex, belowValues, QPen(Qt::NoPen),
                           QStringLiteral("below the axis (zero): %1 values").arg(belowIndex.size()), legend);
    marks->setLineStyle(QCPGraph::lsNone);
    marks->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssTriangleInverted, s.clean, s.clean, 7));
  }
  QCPAxis* y = left->axis(QCPAxis::atLeft);
  logScale(y);
  y->setLabel(QStringLiteral("singular value"));
  y->setRange(floor, top);
  left->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("index i"));
  left->axis(QCPAxis::atBottom)->setRange(0.5, index.size() + 0.5);

  QCPAxisRect* right = rects[1];
  QCPLegend* legendRight = legendIn(plot, right, Qt::AlignTop | Qt::AlignRight);
  auto* bars = new QCPBars(right->axis(QCPAxis::atBottom), right->axis(QCPAxis::atLeft));
  QVector<double> shifts, entries;
  for (int i = 0; i < 2 * view.N && i < fit.K.size(); ++i) {
    shifts << static_cast<double>(i - view.N + 1);
    entries << fit.K(i);
  }
  bars->setData(shifts, entries, true);
  bars->setWidth(0.7);
  bars->setPen(QPen(s.input, 0.8));
  bars->setBrush(QColor(s.input.red(), s.input.green(), s.input.blue(), 150));
  QStringList derivatives;
  for (Eigen::Index i = 2 * view.N; i < fit.K.size(); ++i)
    derivatives << QStringLiteral("y_d^(%1): %2").arg(i - 2 * view.N + 1).arg(QString::number(fit.K(i), 'g', 4));
  bars->setName(QStringLiteral("K for y_d(t - d dt), dt = %1 s").arg(view.dt));
  bars->addToLegend(legendRight);
  noteIn(plot, right, 0.02, 0.98, Qt::AlignBottom | Qt::AlignLeft,
         QStringLiteral("K for the derivatives\n%1").arg(derivatives.join(QLatin1Char('\n'))));
  right->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("shift d (negative: preview)"));
  right->axis(QCPAxis::atBottom)->setRange(-view.N + 0.2, view.N + 0.8);
  right->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("K entry"));
  right->axis(QCPAxis::atLeft)->rescale();
  const QCPRange r = right->axis(QCPAxis::atLeft)->range();
  const double pad = 0.25 * (r.size() > 0 ? r.size() : 1.0);
  right->axis(QCPAxis::atLeft)->setRange(r.lower - pad, r.upper + pad);
}

void regularisationFigure(QCustomPlot& plot, const CaseView& view, LambdaChoice choice) {
  const Style& s = style();
  const OperatorFit& fit = view.result->fit;
  const RegularisationPath& path = fit.path;
  const std::vector<QCPAxisRect*> rects =
      layout(plot, QStringLiteral("Ridge trade-off: %1, %2").arg(view.label, runCaption(view)), 2, false);
  const QString criterion = choice == LambdaChoice::holdout ? QStringLiteral("held-out RMS residual") : QStringLiteral("GCV(lambda)");
  const QString rule = choice == LambdaChoice::gcv       ? QStringLiteral("the GCV minimum")
                       : choice == LambdaChoice::holdout ? QStringLiteral("the hold-out minimum")
                                                         : QStringLiteral("fixed");
  QVector<double> lambda, values, residual, norm;  // positive points only: log axes
  for (std::size_t k = 0; k < path.lambda.size() && k < path.criterion.size() && k < path.residual.size() && k < path.norm.size(); ++k) {
    if (!(path.lambda[k] > 0.0 && path.criterion[k] > 0.0 && path.residual[k] > 0.0 && path.norm[k] > 0.0)) continue;
    lambda << path.lambda[k];
    values << path.criterion[k];
    residual << path.residual[k];
    norm << path.norm[k];
  }
  const QPen chosenPen(s.clean, s.line);
  const QCPScatterStyle dots(QCPScatterStyle::ssDisc, s.input, 3);
  const QCPScatterStyle chosenDot(QCPScatterStyle::ssCircle, chosenPen, Qt::white, 9);

  QCPAxisRect* left = rects[0];
  QCPLegend* legend = legendIn(plot, left, Qt::AlignTop | Qt::AlignLeft);
  line(plot, left, lambda, values, QPen(s.input, s.line), criterion, legend)->setScatterStyle(dots);
  verticalMark(plot, left, fit.lambda, QPen(s.clean, s.referenceLine, Qt::DashLine));
  QCPGraph* chosen = line(plot, left, {fit.lambda}, {logInterpolated(lambda, values, fit.lambda)}, QPen(Qt::NoPen),
                          QStringLiteral("chosen lambda = %1 (%2)").arg(shortNumber(fit.lambda), rule), legend);
  chosen->setScatterStyle(chosenDot);
  left->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("lambda (relative to s1^2)"));
  left->axis(QCPAxis::atLeft)->setLabel(criterion);
  logRange(left->axis(QCPAxis::atBottom), 3.0, 3.0);
  logRange(left->axis(QCPAxis::atLeft), 2.0, 30.0);  // room for the legend

  // The L-curve: ||K_lambda|| against the residual over the grid, lambda growing from the
  // first point (the least-squares end) to the last.
  QCPAxisRect* right = rects[1];
  QCPLegend* legendRight = legendIn(plot, right, Qt::AlignTop | Qt::AlignRight);
  QCPCurve* curve = new QCPCurve(right->axis(QCPAxis::atBottom), right->axis(QCPAxis::atLeft));
  curve->setData(residual, norm);
  curve->setPen(QPen(s.input, s.line));
  curve->setScatterStyle(dots);
  curve->setName(QStringLiteral("over the lambda grid (L-curve)"));
  curve->addToLegend(legendRight);
  const double chosenNorm = fit.K.norm();
  QCPGraph* point = line(plot, right, {fit.residual}, {chosenNorm}, QPen(Qt::NoPen),
                         QStringLiteral("chosen: residual %1, ||K|| %2").arg(shortNumber(fit.residual), shortNumber(chosenNorm)), legendRight);
  point->setScatterStyle(chosenDot);
  if (!lambda.isEmpty()) {
    labelAt(plot, right, residual.front(), norm.front(), Qt::AlignBottom | Qt::AlignLeft,
            QStringLiteral(" lambda = %1").arg(shortNumber(lambda.front())));
    labelAt(plot, right, residual.back(), norm.back(), Qt::AlignTop | Qt::AlignRight,
            QStringLiteral("lambda = %1 ").arg(shortNumber(lambda.back())));
  }
  right->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("residual ||O_d - K^T O|| (all samples)"));
  right->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("||K_lambda||"));
  logRange(right->axis(QCPAxis::atBottom), 2.0, 2.0);
  logRange(right->axis(QCPAxis::atLeft), 2.0, 30.0);
}

}  // namespace koopinv::reports
