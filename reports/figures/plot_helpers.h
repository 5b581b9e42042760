// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file plot_helpers.h
/// The pieces every figure is built from (internal to reports/figures): axis rects laid out
/// under a title, legends, log axes, the shaded evaluation window, curves, notes and marks, in
/// the house style (style.h).

#include <vector>

#include <Eigen/Core>
#include <QPen>
#include <QString>
#include <QVector>

#include <qcustomplot.h>

#include "reports/base/figure_views.h"

namespace koopinv::reports::plot {

QVector<double> toVector(const Eigen::RowVectorXd& values);

/// `values` with everything beyond +-limit set to +-limit. Used with limit = a few times the
/// axis range: the picture is the same (those parts are outside the axis rect either way), and
/// the coordinates stay small (Qt's PDF writer mangles numbers of about 1e8 and more).
QVector<double> clamped(const Eigen::RowVectorXd& values, double limit);

/// A fresh plot's layout: a title row and `panels` axis rects side by side (or stacked).
/// Stacked panels share one left and one right margin (a QCPMarginGroup), so that their x axes
/// are aligned: the same x is at the same pixel column in each.
std::vector<QCPAxisRect*> layout(QCustomPlot& plot, const QString& title, int panels, bool stacked);

/// The style's look of a legend already placed in a layout.
QCPLegend* styledLegend(QCPLegend* legend);

QCPLegend* legendIn(QCustomPlot& plot, QCPAxisRect* rect, Qt::Alignment where);

/// A legend in a row of its own below the plot's panels, centred: for figures with a curve per
/// case, whose legend would hide the curves inside a panel. arrangeLegend lays its entries out
/// once they are all in.
QCPLegend* legendBelow(QCustomPlot& plot);

/// Lays the legend's entries out in as many columns (at most three) as the figure's width holds.
void arrangeLegend(QCPLegend* legend);

/// A logarithmic axis with ticks at the powers of ten.
void logScale(QCPAxis* axis);

/// A curve through (x, y). Its line is drawn as one polyline, except that on raster devices a
/// long solid line is stroked in strips a few device pixels wide (plot_helpers.cpp,
/// drawInStrips): the same outline in every pixel, without the cost Qt's rasteriser has for one
/// stroke that crosses each pixel row many times.
QCPGraph* line(QCustomPlot& plot, QCPAxisRect* rect, const QVector<double>& x, const QVector<double>& y,
               const QPen& pen, const QString& name, QCPLegend* legend);

/// A note inside `rect`, anchored at (x, y) in axis-rect fractions.
void noteIn(QCustomPlot& plot, QCPAxisRect* rect, double x, double y, Qt::Alignment anchor, const QString& text);

/// The evaluation window as a shaded band behind the curves.
void shadeWindow(QCustomPlot& plot, QCPAxisRect* rect, double begin, double end);

/// max |values| over the window, 0 when none is finite.
double windowMax(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end);

/// Symmetric y range covering |values| over the window (the start transient may leave it).
double windowMagnitude(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end);

void timeAxis(QCPAxisRect* rect, const Tracking& tracking);

QString windowText(const CaseView& view);

/// The pen of case i in a figure with a curve per case: the style's case colours, then dashed.
QPen casePen(int i);

/// "diverged at t = 14.0"
QString divergenceText(const Tracking& tracking);

/// A vertical line through `rect` at x (plot coordinates).
void verticalMark(QCustomPlot& plot, QCPAxisRect* rect, double x, const QPen& pen);

/// A diverged entry's mark: a dotted vertical line at its divergence in its pen's colour, and
/// the time beside it, the k-th such note from the top; the time axis spans [begin, end].
void divergenceMark(QCustomPlot& plot, QCPAxisRect* rect, const Tracking& tracking, const QPen& pen, int k, double begin, double end);

/// The start of y_d (referenceStart) as a dashed vertical line in y_d's colour.
void referenceStartMark(QCustomPlot& plot, QCPAxisRect* rect, double start);

/// What the mark of referenceStartMark means, for the figure's note.
QString referenceStartText(double start);

/// The value range of an input figure for inputs between lo and hi: below lo a margin of 0.08
/// of hi - lo, above hi 0.3 of it (room for the notes at the top); hi - lo taken as 1 when it is
/// 0.
QCPRange inputRange(double lo, double hi);

/// The entry whose series reach furthest (a diverged one ends early): its t and y_d span the
/// figure.
const CaseView& longestEntry(const ReferenceView& view);

/// An entry's name in the legend of a figure with a curve per case, with its divergence.
QString entryName(const CaseView& entry);

/// log-log interpolation of (x, y) at x0 inside the range of x (increasing); NaN outside.
double logInterpolated(const QVector<double>& x, const QVector<double>& y, double x0);

/// A log axis rescaled to its data with a margin of `below` and `above` (factors).
void logRange(QCPAxis* axis, double below, double above);

/// A text at plot coordinates (x, y) of `rect`.
void labelAt(QCustomPlot& plot, QCPAxisRect* rect, double x, double y, Qt::Alignment anchor, const QString& text);

}  // namespace koopinv::reports::plot
