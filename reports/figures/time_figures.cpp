// SPDX-License-Identifier: GPL-3.0-or-later
// The figures against time: tracking (after the paper's Figure 1), error (Figure 2), the
// Monte Carlo errors (Figure 3), every case on one test reference, and the inputs.

#include "reports/figures/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <qcustomplot.h>

#include "reports/figures/plot_helpers.h"
#include "reports/base/style.h"

namespace koopinv::reports {

using namespace plot;

namespace {

/// The earlier entry whose error curve errors[i] repeats to 1% of its largest value over the
/// window, or -1: the legend says so, since the later curve hides the earlier one.
int coincidentWith(const std::vector<Eigen::RowVectorXd>& errors, const ReferenceView& view, std::size_t i) {
  const CaseView& entry = view.entries[i];
  if (entry.result->tracking.diverged) return -1;
  const Eigen::RowVectorXd& t = entry.result->tracking.t;
  for (std::size_t j = 0; j < i; ++j) {
    if (view.entries[j].result->tracking.diverged || errors[j].size() != errors[i].size()) continue;
    const double scale = windowMax(t, errors[j], entry.windowBegin, entry.windowEnd);
    if (windowMax(t, errors[i] - errors[j], entry.windowBegin, entry.windowEnd) <= 1e-2 * scale) return static_cast<int>(j);
  }
  return -1;
}

/// The name of an entry's input: the operator's, or a baseline's.
QString inputName(const CaseResult& r) {
  return r.method == Method::koopman ? QStringLiteral("u = <K, Phi(t)> (Eq. 9)")
                                     : QStringLiteral("u of the %1 (model-based)").arg(QString::fromLatin1(methodName(r.method)).replace(QLatin1Char('-'), QLatin1Char(' ')));
}

}  // namespace

void trackingFigure(QCustomPlot& plot, const CaseView& view) {
  const Style& s = style();
  const Tracking& tr = view.result->tracking;
  QCPAxisRect* rect = layout(plot, QStringLiteral("Output tracking: %1, case %2").arg(runCaption(view), view.label), 1, false)[0];
  QCPLegend* legend = legendBelow(plot);  // below the panel: it hides no curve in the window
  shadeWindow(plot, rect, view.windowBegin, view.windowEnd);
  const QVector<double> t = toVector(tr.t);
  line(plot, rect, t, toVector(tr.y), QPen(s.measured, s.thinLine), QStringLiteral("y, measured (with output noise h)"), legend);
  line(plot, rect, t, toVector(tr.yClean), QPen(s.clean, s.line), QStringLiteral("C x, noise-free output"), legend);
  QPen desired(s.desired, s.line, Qt::DashLine);
  line(plot, rect, t, toVector(tr.yd), desired, QStringLiteral("y_d, desired output"), legend);
  arrangeLegend(legend);
  timeAxis(rect, tr);
  rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("output y"));
  double lo = std::min({tr.yd.minCoeff(), tr.yClean.minCoeff(), tr.y.minCoeff()});
  double hi = std::max({tr.yd.maxCoeff(), tr.yClean.maxCoeff(), tr.y.maxCoeff()});
  const double margin = 0.08 * (hi - lo > 0 ? hi - lo : 1.0);
  rect->axis(QCPAxis::atLeft)->setRange(lo - margin, hi + margin);
}

namespace {

/// Whether the tracking had no output noise: the measured y is the noise-free C x, value for
/// value, so that y - y_d and C x - y_d are one curve.
bool noiseFree(const Tracking& tr) { return tr.y.size() == tr.yClean.size() && (tr.y.array() == tr.yClean.array()).all(); }

/// Whether `error` has a start transient in a panel whose value axis spans +-range: some value
/// before the evaluation window lies outside the range (the curve leaves the panel there).
bool leavesTheRange(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& error, double windowBegin, double range) {
  for (Eigen::Index k = 0; k < t.size() && k < error.size(); ++k)
    if (t(k) < windowBegin - 1e-9 && std::isfinite(error(k)) && std::abs(error(k)) > range) return true;
  return false;
}

}  // namespace

void errorFigure(QCustomPlot& plot, const CaseView& view, double bound) {
  const Style& s = style();
  const Tracking& tr = view.result->tracking;
  // Without output noise the measured error is the noise-free one: one panel shows both.
  const bool single = noiseFree(tr);
  const std::vector<QCPAxisRect*> rects =
      layout(plot, QStringLiteral("Tracking error: %1, case %2").arg(runCaption(view), view.label), single ? 1 : 2, true);
  const QVector<double> t = toVector(tr.t);
  const Eigen::RowVectorXd measured = tr.y - tr.yd;
  const Eigen::RowVectorXd clean = tr.yClean - tr.yd;
  const QVector<double> span{tr.t(0), tr.t(tr.t.size() - 1)};
  struct Panel {
    const Eigen::RowVectorXd* error;
    QString name, axis;
    QColor colour;
    double width;
  };
  const std::vector<Panel> panels =
      single ? std::vector<Panel>{{&clean, QStringLiteral("y - y_d = C x - y_d (no output noise)"), QStringLiteral("y - y_d = C x - y_d"),
                                   s.clean, s.line}}
             : std::vector<Panel>{{&measured, QStringLiteral("y - y_d, measured"), QStringLiteral("y - y_d"), s.measured, s.thinLine},
                                  {&clean, QStringLiteral("C x - y_d, noise-free"), QStringLiteral("C x - y_d"), s.clean, s.line}};
  const QString transientText = QStringLiteral("the start transient (x0 = 0) leaves the range");
  // One legend below the panels for the curves of both: it hides no curve in the window.
  QCPLegend* legend = legendBelow(plot);
  bool boundListed = false;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    QCPAxisRect* rect = rects[i];
    shadeWindow(plot, rect, view.windowBegin, view.windowEnd);
    const double magnitude = windowMagnitude(tr.t, *panels[i].error, view.windowBegin, view.windowEnd);
    const bool showBound = bound > 0.0 && bound < 4.0 * magnitude;
    const double range = std::max(magnitude, showBound ? bound : 0.0) * 1.6;
    line(plot, rect, t, clamped(*panels[i].error, 10.0 * range), QPen(panels[i].colour, panels[i].width), panels[i].name, legend);
    if (showBound) {
      QPen pen(s.bound, s.referenceLine, Qt::DashLine);
      line(plot, rect, span, {bound, bound}, pen, QStringLiteral("the paper's bound +-%1").arg(bound), boundListed ? nullptr : legend);
      boundListed = true;
      line(plot, rect, span, {-bound, -bound}, pen, QString(), nullptr);
    }
    timeAxis(rect, tr);
    rect->axis(QCPAxis::atLeft)->setLabel(panels[i].axis);
    rect->axis(QCPAxis::atLeft)->setRange(-range, range);
    // The window's note in the first panel; the transient's, when there is one, in the panel of
    // the noise-free error (the measured one has its noise before the window as well).
    const bool transient = i + 1 == panels.size() && leavesTheRange(tr.t, *panels[i].error, view.windowBegin, range);
    QStringList notes;
    if (i == 0) notes << windowText(view) + QStringLiteral(" (shaded)");
    if (transient) notes << transientText;
    if (!notes.isEmpty()) noteIn(plot, rect, 0.01, 0.02, Qt::AlignTop | Qt::AlignLeft, notes.join(QLatin1Char('\n')));
  }
  arrangeLegend(legend);
}

void monteCarloFigure(QCustomPlot& plot, const MonteCarloView& view) {
  const Style& s = style();
  if (view.curves.empty()) return;
  const CaseView& first = view.curves.front();
  const bool spread = !view.spread.empty();
  const std::vector<QCPAxisRect*> rects = layout(
      plot, QStringLiteral("Monte Carlo identification (Theorem 2): %1").arg(runCaption(first)), spread ? 2 : 1, false);
  QCPAxisRect* left = rects[0];
  // One legend below the panels, for both: it hides no curve in the window.
  QCPLegend* legend = legendBelow(plot);
  shadeWindow(plot, left, first.windowBegin, first.windowEnd);
  double magnitude = 0.0;
  for (const CaseView& c : view.curves)
    if (!c.result->tracking.diverged)
      magnitude = std::max(magnitude, windowMagnitude(c.result->tracking.t, c.result->tracking.yClean - c.result->tracking.yd,
                                                      c.windowBegin, c.windowEnd));
  for (std::size_t i = 0; i < view.curves.size(); ++i) {
    const CaseView& c = view.curves[i];
    const Tracking& tr = c.result->tracking;
    if (tr.diverged) continue;
    const Eigen::RowVectorXd error = tr.yClean - tr.yd;
    const QString name = QStringLiteral("M = %1").arg(c.repetitions);
    const bool plainLabel = QString(c.label).remove(QLatin1Char(' ')) == QString(name).remove(QLatin1Char(' '));
    line(plot, left, toVector(tr.t), clamped(error, 10.0 * magnitude), QPen(s.series[i % 6], s.line),
         plainLabel ? name : QStringLiteral("%1 (case %2)").arg(name, c.label), legend);
  }
  timeAxis(left, first.result->tracking);
  left->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("C x - y_d (undisturbed plant)"));
  left->axis(QCPAxis::atLeft)->setRange(-1.6 * magnitude, 1.6 * magnitude);
  if (!spread) {
    arrangeLegend(legend);
    return;
  }

  // The spread over seeds: a box per M of max_abs_error, with the 1/sqrt(M) law through the
  // median of the smallest M.
  QCPAxisRect* right = rects[1];
  std::map<int, std::vector<double>> byM;
  for (const CaseView& c : view.spread)
    if (c.result->tracking.metrics) byM[c.repetitions].push_back(c.result->tracking.metrics->maxAbsError);
  auto* boxes = new QCPStatisticalBox(right->axis(QCPAxis::atBottom), right->axis(QCPAxis::atLeft));
  boxes->setPen(QPen(s.input, 1.2));
  boxes->setBrush(QColor(s.input.red(), s.input.green(), s.input.blue(), 60));
  boxes->setMedianPen(QPen(s.clean, 2));
  boxes->setWhiskerPen(QPen(s.input, 1.0, Qt::SolidLine));
  boxes->setWidth(0.08);
  QVector<double> lawKeys, lawValues;
  double firstMedian = 0.0;
  int firstM = 0;
  for (const auto& [M, values] : byM) {
    const double median = quantile(values, 0.5);
    boxes->addData(std::log10(M), quantile(values, 0.0), quantile(values, 0.25), median, quantile(values, 0.75),
                   quantile(values, 1.0));
    if (firstM == 0) {
      firstM = M;
      firstMedian = median;
    }
  }
  boxes->setName(QStringLiteral("max |C x - y_d| over %1 seeds").arg(byM.begin()->second.size()));
  boxes->addToLegend(legend);
  for (double x = std::log10(std::max(firstM, 1)); x <= std::log10(byM.rbegin()->first) + 1e-9; x += 0.02) {
    lawKeys << x;
    lawValues << firstMedian / std::sqrt(std::pow(10.0, x) / firstM);
  }
  line(plot, right, lawKeys, lawValues, QPen(s.bound, s.referenceLine, Qt::DashLine), QStringLiteral("1 / sqrt(M) law"), legend);
  arrangeLegend(legend);
  QSharedPointer<QCPAxisTickerText> ticker(new QCPAxisTickerText);
  for (const auto& [M, values] : byM) ticker->addTick(std::log10(M), QString::number(M));
  right->axis(QCPAxis::atBottom)->setTicker(ticker);
  right->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("repetitions M (log scale)"));
  right->axis(QCPAxis::atBottom)->setRange(std::log10(byM.begin()->first) - 0.25, std::log10(byM.rbegin()->first) + 0.25);
  logScale(right->axis(QCPAxis::atLeft));
  right->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("max |C x - y_d| on the window"));
  right->axis(QCPAxis::atLeft)->rescale();
  const QCPRange r = right->axis(QCPAxis::atLeft)->range();
  right->axis(QCPAxis::atLeft)->setRange(r.lower / 2.0, r.upper * 4.0);
}

void referenceTrackingFigure(QCustomPlot& plot, const ReferenceView& view) {
  const Style& s = style();
  if (view.entries.empty()) return;
  const CaseView& longest = longestEntry(view);
  const Tracking& span = longest.result->tracking;
  QCPAxisRect* rect =
      layout(plot, QStringLiteral("Tracking \"%1\": %2").arg(view.reference, runCaption(longest)), 1, false)[0];
  QCPLegend* legend = legendBelow(plot);
  shadeWindow(plot, rect, longest.windowBegin, longest.windowEnd);
  // The range is y_d's with a margin: a poor or diverging case leaves it rather than flattening
  // the others.
  double lo = span.yd.minCoeff(), hi = span.yd.maxCoeff();
  const double pad = 0.3 * (hi - lo > 0.0 ? hi - lo : std::max(1.0, std::abs(hi)));
  lo -= pad;
  hi += pad;
  const double limit = 10.0 * std::max(std::abs(lo), std::abs(hi));
  // y_d first in the legend, drawn on a layer above the curves that track it.
  QCPGraph* desired = line(plot, rect, toVector(span.t), toVector(span.yd), QPen(s.desired, s.line, Qt::DashLine),
                           QStringLiteral("y_d, desired output"), legend);
  plot.addLayer(QStringLiteral("desired"), plot.layer(QStringLiteral("main")), QCustomPlot::limAbove);
  desired->setLayer(QStringLiteral("desired"));
  int diverged = 0;
  for (std::size_t i = 0; i < view.entries.size(); ++i) {
    const Tracking& tr = view.entries[i].result->tracking;
    const QPen pen = casePen(view.colours[i]);
    line(plot, rect, toVector(tr.t), clamped(tr.yClean, limit), pen, entryName(view.entries[i]), legend);
    if (tr.diverged) divergenceMark(plot, rect, tr, pen, diverged++, span.t(0), span.t(span.t.size() - 1));
  }
  arrangeLegend(legend);
  timeAxis(rect, span);
  rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("C x (noise-free output), y_d"));
  rect->axis(QCPAxis::atLeft)->setRange(lo, hi);
  noteIn(plot, rect, 0.01, 0.98, Qt::AlignBottom | Qt::AlignLeft,
         windowText(longest) + QStringLiteral(" (shaded); curves beyond the range are clipped"));
}

void referenceErrorFigure(QCustomPlot& plot, const ReferenceView& view) {
  if (view.entries.empty()) return;
  const CaseView& longest = longestEntry(view);
  const Tracking& span = longest.result->tracking;
  QCPAxisRect* rect =
      layout(plot, QStringLiteral("Tracking error on \"%1\": %2").arg(view.reference, runCaption(longest)), 1, false)[0];
  QCPLegend* legend = legendBelow(plot);
  shadeWindow(plot, rect, longest.windowBegin, longest.windowEnd);
  std::vector<Eigen::RowVectorXd> errors;
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (const CaseView& e : view.entries) {
    const Tracking& tr = e.result->tracking;
    errors.push_back((tr.yClean - tr.yd).cwiseAbs());
    if (tr.diverged) continue;
    const double m = windowMagnitude(tr.t, errors.back(), e.windowBegin, e.windowEnd);
    smallest = std::min(smallest, m);
    largest = std::max(largest, m);
  }
  if (!std::isfinite(smallest)) {  // every entry diverged
    smallest = 1e-6;
    largest = 1.0;
  }
  // Three decades below the smallest window maximum: the curves' dips (zero crossings of the
  // error) go down to the floor.
  const double bottom = smallest * 1e-3, top = largest * 30.0;
  int diverged = 0;
  for (std::size_t i = 0; i < view.entries.size(); ++i) {
    const Tracking& tr = view.entries[i].result->tracking;
    QVector<double> values = toVector(errors[i]);
    for (double& v : values) v = std::clamp(v, bottom / 10.0, top * 10.0);
    const QPen pen = casePen(view.colours[i]);
    const int same = coincidentWith(errors, view, i);
    const QString name = same < 0 ? entryName(view.entries[i])
                                  : QStringLiteral("%1 (on top of %2)").arg(view.entries[i].label, view.entries[static_cast<std::size_t>(same)].label);
    line(plot, rect, toVector(tr.t), values, pen, name, legend);
    if (tr.diverged) divergenceMark(plot, rect, tr, pen, diverged++, span.t(0), span.t(span.t.size() - 1));
  }
  arrangeLegend(legend);
  timeAxis(rect, span);
  QCPAxis* y = rect->axis(QCPAxis::atLeft);
  logScale(y);
  y->setLabel(QStringLiteral("|C x - y_d| (noise-free, log scale)"));
  y->setRange(bottom, top);
  noteIn(plot, rect, 0.01, 0.98, Qt::AlignBottom | Qt::AlignLeft, windowText(longest) + QStringLiteral(" (shaded)"));
}

void inputFigure(QCustomPlot& plot, const CaseView& view) {
  const Style& s = style();
  const Tracking& tr = view.result->tracking;
  QCPAxisRect* rect = layout(plot, QStringLiteral("Input: %1, case %2").arg(runCaption(view), view.label), 1, false)[0];
  shadeWindow(plot, rect, view.windowBegin, view.windowEnd);
  line(plot, rect, toVector(tr.t), toVector(tr.u), QPen(s.input, s.line), QString(), nullptr);
  timeAxis(rect, tr);
  rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("input ") + inputName(*view.result));
  rect->axis(QCPAxis::atLeft)->setRange(tr.u.size() ? inputRange(tr.u.minCoeff(), tr.u.maxCoeff()) : QCPRange(-1.0, 1.0));
  const double begin = tr.t.size() ? tr.t(0) : 0.0, end = tr.t.size() ? tr.t(tr.t.size() - 1) : 1.0;
  QString note = windowText(view) + QStringLiteral(" (shaded)");
  if (const std::optional<double> start = referenceStart(tr)) {
    referenceStartMark(plot, rect, *start);
    note += QLatin1Char('\n') + referenceStartText(*start);
  }
  // The notes in the room above the curve: the window and the start first, a divergence below.
  if (tr.diverged) divergenceMark(plot, rect, tr, QPen(s.input, s.line), 2, begin, end);
  noteIn(plot, rect, 0.01, 0.02, Qt::AlignTop | Qt::AlignLeft, note);
}

void referenceInputFigure(QCustomPlot& plot, const ReferenceView& view) {
  if (view.entries.empty()) return;
  const CaseView& longest = longestEntry(view);
  const Tracking& span = longest.result->tracking;
  QCPAxisRect* rect = layout(plot, QStringLiteral("Inputs on \"%1\": %2").arg(view.reference, runCaption(longest)), 1, false)[0];
  QCPLegend* legend = legendBelow(plot);
  shadeWindow(plot, rect, longest.windowBegin, longest.windowEnd);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CaseView& e : view.entries) {
    const Tracking& tr = e.result->tracking;
    if (tr.diverged || tr.u.size() == 0) continue;
    lo = std::min(lo, tr.u.minCoeff());
    hi = std::max(hi, tr.u.maxCoeff());
  }
  if (!std::isfinite(lo)) {  // every entry diverged
    lo = -1.0;
    hi = 1.0;
  }
  const QCPRange range = inputRange(lo, hi);
  const double limit = 10.0 * std::max(std::abs(range.lower), std::abs(range.upper));
  const double begin = span.t(0), end = span.t(span.t.size() - 1);
  int diverged = 0;
  for (std::size_t i = 0; i < view.entries.size(); ++i) {
    const Tracking& tr = view.entries[i].result->tracking;
    const QPen pen = casePen(view.colours[i]);
    line(plot, rect, toVector(tr.t), clamped(tr.u, limit), pen, entryName(view.entries[i]), legend);
    if (tr.diverged) divergenceMark(plot, rect, tr, pen, 2 + diverged++, begin, end);  // below the notes
  }
  arrangeLegend(legend);
  timeAxis(rect, span);
  rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("input u"));
  rect->axis(QCPAxis::atLeft)->setRange(range);
  QString note = windowText(longest) + QStringLiteral(" (shaded); inputs beyond the range are clipped");
  if (const std::optional<double> start = referenceStart(span)) {
    referenceStartMark(plot, rect, *start);
    note += QLatin1Char('\n') + referenceStartText(*start);
  }
  noteIn(plot, rect, 0.01, 0.02, Qt::AlignTop | Qt::AlignLeft, note);
}

}  // namespace koopinv::reports
