// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <type_traits>

#include <QRegularExpression>

#include <qcustomplot.h>

#include "reports/style.h"

namespace koopinv::reports {
namespace {

QVector<double> toVector(const Eigen::RowVectorXd& values) {
  return QVector<double>(values.data(), values.data() + values.size());
}

/// `values` with everything beyond +-limit set to +-limit. Used with limit = a few times the
/// axis range: the picture is the same (those parts are outside the axis rect either way), and
/// the coordinates stay small (Qt's PDF writer mangles numbers of about 1e8 and more).
QVector<double> clamped(const Eigen::RowVectorXd& values, double limit) {
  QVector<double> v = toVector(values);
  for (double& x : v) x = std::clamp(x, -limit, limit);
  return v;
}

/// A fresh plot's layout: a title row and `panels` axis rects side by side (or stacked).
std::vector<QCPAxisRect*> layout(QCustomPlot& plot, const QString& title, int panels, bool stacked) {
  const Style& s = style();
  plot.plotLayout()->clear();
  plot.setAutoAddPlottableToLegend(false);  // each panel has its own legend, filled explicitly
  plot.setBackground(Qt::white);
  auto* heading = new QCPTextElement(&plot, title, styleFont(s.titleSize, true));
  heading->setTextColor(s.axis);
  plot.plotLayout()->addElement(0, 0, heading);
  auto* grid = new QCPLayoutGrid;
  plot.plotLayout()->addElement(1, 0, grid);
  std::vector<QCPAxisRect*> rects;
  for (int i = 0; i < panels; ++i) {
    auto* rect = new QCPAxisRect(&plot);
    if (stacked) {
      grid->addElement(i, 0, rect);
    } else {
      grid->addElement(0, i, rect);
    }
    for (QCPAxis* axis : rect->axes()) {
      axis->setLabelFont(styleFont(s.labelSize));
      axis->setTickLabelFont(styleFont(s.tickSize));
      axis->setBasePen(QPen(s.axis, 1));
      axis->setTickPen(QPen(s.axis, 1));
      axis->setSubTickPen(QPen(s.axis, 1));
      axis->setLabelColor(s.axis);
      axis->setTickLabelColor(s.axis);
      axis->grid()->setPen(QPen(s.grid, 1, Qt::SolidLine));
      axis->grid()->setZeroLinePen(QPen(s.grid.darker(115), 1));
    }
    rect->axis(QCPAxis::atTop)->setVisible(false);
    rect->axis(QCPAxis::atRight)->setVisible(false);
    rects.push_back(rect);
  }
  return rects;
}

/// The style's look of a legend already placed in a layout.
QCPLegend* styledLegend(QCPLegend* legend) {
  const Style& s = style();
  legend->setLayer(QStringLiteral("legend"));
  legend->setFont(styleFont(s.legendSize));
  legend->setBrush(QColor(255, 255, 255, 235));
  legend->setBorderPen(QPen(s.grid.darker(120), 1));
  legend->setIconSize(24, 10);
  return legend;
}

QCPLegend* legendIn(QCustomPlot& plot, QCPAxisRect* rect, Qt::Alignment where) {
  auto* legend = new QCPLegend;
  rect->insetLayout()->addElement(legend, where);
  (void)plot;
  return styledLegend(legend);
}

/// A legend in a row of its own below the plot's panels, centred: for figures with a curve per
/// case, whose legend would hide the curves inside a panel. arrangeLegend lays its entries out
/// once they are all in.
QCPLegend* legendBelow(QCustomPlot& plot) {
  auto* row = new QCPLayoutGrid;
  plot.plotLayout()->addElement(2, 0, row);
  plot.plotLayout()->setRowStretchFactor(2, 0.001);  // the legend's height, no more
  row->setMargins(QMargins(0, 2, 0, 8));
  auto* legend = new QCPLegend;
  row->addElement(0, 0, new QCPLayoutElement(&plot));
  row->addElement(0, 1, legend);
  row->addElement(0, 2, new QCPLayoutElement(&plot));
  row->setColumnStretchFactors({1.0, 0.001, 1.0});
  return styledLegend(legend);
}

/// Lays the legend's entries out in as many columns (at most three) as the figure's width holds.
void arrangeLegend(QCPLegend* legend) {
  const QFontMetricsF metrics(legend->font());
  double widest = 0.0;
  for (int i = 0; i < legend->itemCount(); ++i)
    if (auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(i)))
      widest = std::max(widest, metrics.horizontalAdvance(item->plottable()->name()));
  const double entry = widest + legend->iconSize().width() + legend->iconTextPadding() + 16.0;
  const int columns = std::clamp(static_cast<int>((style().logicalSize.width() - 20.0) / entry), 1, 3);
  legend->setWrap(columns);
  legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);
}

/// A logarithmic axis with ticks at the powers of ten.
void logScale(QCPAxis* axis) {
  axis->setScaleType(QCPAxis::stLogarithmic);
  axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  axis->setNumberFormat(QStringLiteral("eb"));
  axis->setNumberPrecision(0);
}

QCPGraph* line(QCustomPlot& plot, QCPAxisRect* rect, const QVector<double>& x, const QVector<double>& y,
               const QPen& pen, const QString& name, QCPLegend* legend) {
  QCPGraph* graph = plot.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
  graph->setData(x, y, true);
  graph->setPen(pen);
  graph->setName(name);
  // Adaptive sampling keeps each pixel column's extremes: the picture of every point, faster.
  graph->setAdaptiveSampling(true);
  if (legend) graph->addToLegend(legend);
  return graph;
}

/// A note inside `rect`, anchored at (x, y) in axis-rect fractions.
void noteIn(QCustomPlot& plot, QCPAxisRect* rect, double x, double y, Qt::Alignment anchor, const QString& text) {
  auto* note = new QCPItemText(&plot);
  note->setClipAxisRect(rect);
  note->position->setAxisRect(rect);
  note->position->setType(QCPItemPosition::ptAxisRectRatio);
  note->position->setCoords(x, y);
  note->setPositionAlignment(anchor);
  note->setTextAlignment(Qt::AlignLeft);
  note->setFont(styleFont(style().legendSize));
  note->setColor(style().axis);
  note->setText(text);
}

/// The evaluation window as a shaded band behind the curves.
void shadeWindow(QCustomPlot& plot, QCPAxisRect* rect, double begin, double end) {
  auto* band = new QCPItemRect(&plot);
  band->setClipAxisRect(rect);
  band->setLayer(QStringLiteral("background"));
  for (QCPItemPosition* p : {band->topLeft, band->bottomRight}) {
    p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    p->setAxisRect(rect);
    p->setTypeX(QCPItemPosition::ptPlotCoords);
    p->setTypeY(QCPItemPosition::ptAxisRectRatio);
  }
  band->topLeft->setCoords(begin, 0.0);
  band->bottomRight->setCoords(end, 1.0);
  band->setPen(Qt::NoPen);
  band->setBrush(style().window);
}

/// max |values| over the window, 0 when none is finite.
double windowMax(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < t.size() && k < values.size(); ++k)
    if (t(k) >= begin - 1e-9 && t(k) <= end + 1e-9 && std::isfinite(values(k))) m = std::max(m, std::abs(values(k)));
  return m;
}

/// Symmetric y range covering |values| over the window (the start transient may leave it).
double windowMagnitude(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end) {
  const double m = windowMax(t, values, begin, end);
  return m > 0.0 ? m : 1.0;
}

void timeAxis(QCPAxisRect* rect, const Tracking& tracking) {
  rect->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("t (s)"));
  if (tracking.t.size() > 1) rect->axis(QCPAxis::atBottom)->setRange(tracking.t(0), tracking.t(tracking.t.size() - 1));
}

QString windowText(const CaseView& view) {
  return QStringLiteral("evaluation window [%1, %2] s").arg(view.windowBegin).arg(view.windowEnd);
}

/// The pen of case i in a figure with a curve per case: the style's case colours, then dashed.
QPen casePen(int i) {
  const Style& s = style();
  constexpr int colours = static_cast<int>(std::extent_v<decltype(Style::cases)>);
  QPen pen(s.cases[i % colours], s.line);
  if ((i / colours) % 2 == 1) pen.setStyle(Qt::DashLine);
  return pen;
}

/// "diverged at t = 14.0"
QString divergenceText(const Tracking& tracking) {
  return QStringLiteral("diverged at t = %1").arg(tracking.divergedAt, 0, 'f', 1);
}

/// A vertical line through `rect` at x (plot coordinates).
void verticalMark(QCustomPlot& plot, QCPAxisRect* rect, double x, const QPen& pen) {
  auto* mark = new QCPItemLine(&plot);
  mark->setClipAxisRect(rect);
  for (QCPItemPosition* p : {mark->start, mark->end}) {
    p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    p->setAxisRect(rect);
    p->setTypeX(QCPItemPosition::ptPlotCoords);
    p->setTypeY(QCPItemPosition::ptAxisRectRatio);
  }
  mark->start->setCoords(x, 0.0);
  mark->end->setCoords(x, 1.0);
  mark->setPen(pen);
}

/// A diverged entry's mark: a dotted vertical line at its divergence in its pen's colour, and
/// the time beside it, the k-th such note from the top; the time axis spans [begin, end].
void divergenceMark(QCustomPlot& plot, QCPAxisRect* rect, const Tracking& tracking, const QPen& pen, int k, double begin, double end) {
  verticalMark(plot, rect, tracking.divergedAt, QPen(pen.color(), style().referenceLine, Qt::DotLine));
  auto* note = new QCPItemText(&plot);
  note->setClipAxisRect(rect);
  note->position->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
  note->position->setAxisRect(rect);
  note->position->setTypeX(QCPItemPosition::ptPlotCoords);
  note->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
  note->position->setCoords(tracking.divergedAt, 0.02 + 0.07 * k);
  // Left of the line, unless the line is near the left edge.
  const bool left = tracking.divergedAt > begin + 0.3 * (end - begin);
  note->setPositionAlignment(Qt::AlignTop | (left ? Qt::AlignRight : Qt::AlignLeft));
  note->setPadding(left ? QMargins(0, 0, 4, 0) : QMargins(4, 0, 0, 0));
  note->setFont(styleFont(style().legendSize));
  note->setColor(pen.color());
  note->setText(divergenceText(tracking));
}

/// The entry whose series reach furthest (a diverged one ends early): its t and y_d span the
/// figure.
const CaseView& longestEntry(const ReferenceView& view) {
  return *std::max_element(view.entries.begin(), view.entries.end(), [](const CaseView& a, const CaseView& b) {
    return a.result->tracking.t.size() < b.result->tracking.t.size();
  });
}

/// An entry's name in the legend of a figure with a curve per case, with its divergence.
QString entryName(const CaseView& entry) {
  const Tracking& tr = entry.result->tracking;
  return tr.diverged ? QStringLiteral("%1 (%2)").arg(entry.label, divergenceText(tr)) : entry.label;
}

}  // namespace

QString shortNumber(double value) {
  if (!std::isfinite(value)) return QStringLiteral("n/a");
  if (value == 0.0) return QStringLiteral("0");
  int exponent = static_cast<int>(std::floor(std::log10(std::abs(value))));
  double mantissa = std::round(value / std::pow(10.0, exponent) * 10.0) / 10.0;
  if (std::abs(mantissa) >= 10.0) {
    mantissa /= 10.0;
    ++exponent;
  }
  if (exponent >= -2 && exponent <= 2) return QString::number(mantissa * std::pow(10.0, exponent), 'g', 2);
  return QStringLiteral("%1e%2").arg(mantissa, 0, 'f', 1).arg(exponent);
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

QString runCaption(const CaseView& view) {
  return QStringLiteral("%1, run %2 (seed %3)").arg(view.study).arg(view.runId).arg(view.seed);
}

void trackingFigure(QCustomPlot& plot, const CaseView& view) {
  const Style& s = style();
  const Tracking& tr = view.result->tracking;
  QCPAxisRect* rect = layout(plot, QStringLiteral("Output tracking: %1, case %2").arg(runCaption(view), view.label), 1, false)[0];
  QCPLegend* legend = legendIn(plot, rect, Qt::AlignTop | Qt::AlignRight);
  shadeWindow(plot, rect, view.windowBegin, view.windowEnd);
  const QVector<double> t = toVector(tr.t);
  line(plot, rect, t, toVector(tr.y), QPen(s.measured, s.thinLine), QStringLiteral("y, measured (with output noise h)"), legend);
  line(plot, rect, t, toVector(tr.yClean), QPen(s.clean, s.line), QStringLiteral("C x, noise-free output"), legend);
  QPen desired(s.desired, s.line, Qt::DashLine);
  line(plot, rect, t, toVector(tr.yd), desired, QStringLiteral("y_d, desired output"), legend);
  timeAxis(rect, tr);
  rect->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("output y"));
  double lo = std::min({tr.yd.minCoeff(), tr.yClean.minCoeff(), tr.y.minCoeff()});
  double hi = std::max({tr.yd.maxCoeff(), tr.yClean.maxCoeff(), tr.y.maxCoeff()});
  const double margin = 0.08 * (hi - lo > 0 ? hi - lo : 1.0);
  rect->axis(QCPAxis::atLeft)->setRange(lo - margin, hi + margin + 0.25 * (hi - lo));  // room for the legend
}

void errorFigure(QCustomPlot& plot, const CaseView& view, double bound) {
  const Style& s = style();
  const Tracking& tr = view.result->tracking;
  const std::vector<QCPAxisRect*> rects =
      layout(plot, QStringLiteral("Tracking error: %1, case %2").arg(runCaption(view), view.label), 2, true);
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
  const Panel panels[2] = {{&measured, QStringLiteral("y - y_d, measured"), QStringLiteral("y - y_d"), s.measured, s.thinLine},
                           {&clean, QStringLiteral("C x - y_d, noise-free"), QStringLiteral("C x - y_d"), s.clean, s.line}};
  for (int i = 0; i < 2; ++i) {
    QCPAxisRect* rect = rects[static_cast<std::size_t>(i)];
    QCPLegend* legend = legendIn(plot, rect, Qt::AlignTop | Qt::AlignRight);
    shadeWindow(plot, rect, view.windowBegin, view.windowEnd);
    const double magnitude = windowMagnitude(tr.t, *panels[i].error, view.windowBegin, view.windowEnd);
    const bool showBound = bound > 0.0 && bound < 4.0 * magnitude;
    const double range = std::max(magnitude, showBound ? bound : 0.0) * 1.6;
    line(plot, rect, t, clamped(*panels[i].error, 10.0 * range), QPen(panels[i].colour, panels[i].width), panels[i].name, legend);
    if (showBound) {
      QPen pen(s.bound, s.referenceLine, Qt::DashLine);
      line(plot, rect, span, {bound, bound}, pen, QStringLiteral("the paper's bound +-%1").arg(bound), legend);
      line(plot, rect, span, {-bound, -bound}, pen, QString(), nullptr);
    }
    timeAxis(rect, tr);
    rect->axis(QCPAxis::atLeft)->setLabel(panels[i].axis);
    rect->axis(QCPAxis::atLeft)->setRange(-range, range);
    noteIn(plot, rect, 0.01, 0.02, Qt::AlignTop | Qt::AlignLeft,
           i == 0 ? windowText(view) + QStringLiteral(" (shaded)") : QStringLiteral("the start transient (x0 = 0) leaves the range"));
  }
}

void monteCarloFigure(QCustomPlot& plot, const MonteCarloView& view) {
  const Style& s = style();
  if (view.curves.empty()) return;
  const CaseView& first = view.curves.front();
  const bool spread = !view.spread.empty();
  const std::vector<QCPAxisRect*> rects = layout(
      plot, QStringLiteral("Monte Carlo identification (Theorem 2): %1").arg(runCaption(first)), spread ? 2 : 1, false);
  QCPAxisRect* left = rects[0];
  QCPLegend* legend = legendIn(plot, left, Qt::AlignTop | Qt::AlignRight);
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
  if (!spread) return;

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
  QCPLegend* legendRight = legendIn(plot, right, Qt::AlignTop | Qt::AlignRight);
  boxes->addToLegend(legendRight);
  for (double x = std::log10(std::max(firstM, 1)); x <= std::log10(byM.rbegin()->first) + 1e-9; x += 0.02) {
    lawKeys << x;
    lawValues << firstMedian / std::sqrt(std::pow(10.0, x) / firstM);
  }
  line(plot, right, lawKeys, lawValues, QPen(s.bound, s.referenceLine, Qt::DashLine), QStringLiteral("1 / sqrt(M) law"), legendRight);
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
  const double floor = smallest / 10.0;
  QVector<double> index, values;
  for (Eigen::Index i = 0; i < fit.singularValues.size(); ++i) {
    index << static_cast<double>(i + 1);
    // Exact zeros cannot be drawn on a log axis: they sit on its floor.
    values << std::max(fit.singularValues(i), floor);
  }
  QCPGraph* sv = line(plot, left, index, values, QPen(s.input, s.line), QStringLiteral("singular values of O"), legend);
  sv->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, s.input, Qt::white, 5));
  line(plot, left, {0.5, index.size() + 0.5}, {cutoff, cutoff}, QPen(s.bound, s.referenceLine, Qt::DashLine),
       QStringLiteral("threshold %1 x s1: rank %2").arg(fit.threshold).arg(fit.rank), legend);
  QCPAxis* y = left->axis(QCPAxis::atLeft);
  logScale(y);
  y->setLabel(QStringLiteral("singular value"));
  y->setRange(floor, (fit.singularValues.size() ? fit.singularValues(0) : 1.0) * 100.0);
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

std::optional<SweepView> sweepOf(const std::vector<CaseView>& cases) {
  std::set<int> Ns;
  std::set<double> dts;
  for (const CaseView& c : cases) {
    Ns.insert(c.N);
    dts.insert(c.dt);
  }
  if (Ns.size() < 2 || dts.size() < 2) return std::nullopt;
  SweepView view;
  view.first = cases.front();
  view.N.assign(Ns.begin(), Ns.end());
  view.dt.assign(dts.begin(), dts.end());
  view.metric = QStringLiteral("max |y - y_d|");
  view.error = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(view.dt.size()), static_cast<Eigen::Index>(view.N.size()),
                                         std::numeric_limits<double>::quiet_NaN());
  for (const CaseView& c : cases) {
    if (!c.result->tracking.metrics) continue;
    const auto col = std::find(view.N.begin(), view.N.end(), c.N) - view.N.begin();
    const auto row = std::find(view.dt.begin(), view.dt.end(), c.dt) - view.dt.begin();
    view.error(row, col) = c.result->tracking.metrics->maxAbsError;
  }
  return view;
}

void sweepFigure(QCustomPlot& plot, const SweepView& view) {
  const Style& s = style();
  const std::vector<QCPAxisRect*> rects =
      layout(plot, QStringLiteral("Theorem 1: the error against N and dt, %1").arg(runCaption(view.first)), 2, false);
  const Eigen::Index rows = view.error.rows(), cols = view.error.cols();

  // Left: the colour map, cells by index with the grid's values as tick labels.
  QCPAxisRect* left = rects[0];
  auto* map = new QCPColorMap(left->axis(QCPAxis::atBottom), left->axis(QCPAxis::atLeft));
  map->data()->setSize(static_cast<int>(cols), static_cast<int>(rows));
  map->data()->setRange(QCPRange(0, static_cast<double>(cols - 1)), QCPRange(0, static_cast<double>(rows - 1)));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      const double e = view.error(r, c);
      const double z = e > 0.0 && std::isfinite(e) ? std::log10(e) : std::numeric_limits<double>::quiet_NaN();
      map->data()->setCell(static_cast<int>(c), static_cast<int>(r), z);
      if (std::isfinite(z)) {
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  QCPColorGradient gradient;
  gradient.clearColorStops();
  for (int i = 0; i <= 8; ++i) gradient.setColorStopAt(i / 8.0, viridis(i / 8.0));
  gradient.setNanHandling(QCPColorGradient::nhNanColor);
  gradient.setNanColor(QColor(255, 255, 255));
  map->setGradient(gradient);
  map->setInterpolate(false);
  map->setDataRange(QCPRange(std::floor(lo), std::ceil(hi) > std::floor(lo) ? std::ceil(hi) : std::floor(lo) + 1));
  auto* scale = new QCPColorScale(&plot);
  scale->setType(QCPAxis::atRight);
  scale->setDataRange(map->dataRange());
  scale->setGradient(gradient);
  scale->axis()->setLabel(QStringLiteral("log10 %1").arg(view.metric));
  scale->axis()->setLabelFont(styleFont(s.labelSize));
  scale->axis()->setTickLabelFont(styleFont(s.tickSize));
  scale->setBarWidth(12);
  map->setColorScale(scale);
  auto* grid = static_cast<QCPLayoutGrid*>(plot.plotLayout()->element(1, 0));
  grid->insertColumn(1);
  grid->addElement(0, 1, scale);
  auto* group = new QCPMarginGroup(&plot);
  left->setMarginGroup(QCP::msBottom | QCP::msTop, group);
  scale->setMarginGroup(QCP::msBottom | QCP::msTop, group);
  QSharedPointer<QCPAxisTickerText> xTicks(new QCPAxisTickerText), yTicks(new QCPAxisTickerText);
  const int xEvery = static_cast<int>(std::max<Eigen::Index>(1, cols / 8));
  const int yEvery = static_cast<int>(std::max<Eigen::Index>(1, rows / 8));
  for (Eigen::Index c = 0; c < cols; c += xEvery) xTicks->addTick(static_cast<double>(c), QString::number(view.N[static_cast<std::size_t>(c)]));
  for (Eigen::Index r = 0; r < rows; r += yEvery) yTicks->addTick(static_cast<double>(r), QString::number(view.dt[static_cast<std::size_t>(r)]));
  left->axis(QCPAxis::atBottom)->setTicker(xTicks);
  left->axis(QCPAxis::atLeft)->setTicker(yTicks);
  left->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("N (shifts each way)"));
  left->axis(QCPAxis::atLeft)->setLabel(QStringLiteral("dt (s)"));
  left->axis(QCPAxis::atBottom)->setRange(-0.5, static_cast<double>(cols) - 0.5);
  left->axis(QCPAxis::atLeft)->setRange(-0.5, static_cast<double>(rows) - 0.5);
  left->axis(QCPAxis::atBottom)->grid()->setVisible(false);
  left->axis(QCPAxis::atLeft)->grid()->setVisible(false);

  // Right: the error against the preview N dt, a line per dt, and e^(-N dt) through the
  // largest error for comparison.
  QCPAxisRect* right = rects[1];
  QCPLegend* legend = legendIn(plot, right, Qt::AlignTop | Qt::AlignRight);
  const Eigen::Index shown = std::min<Eigen::Index>(rows, 5);
  double largest = 0.0, longest = 0.0;
  for (Eigen::Index k = 0; k < shown; ++k) {
    const Eigen::Index r = shown > 1 ? k * (rows - 1) / (shown - 1) : 0;
    QVector<double> x, y;
    for (Eigen::Index c = 0; c < cols; ++c) {
      const double e = view.error(r, c);
      if (!(e > 0.0) || !std::isfinite(e)) continue;
      x << view.N[static_cast<std::size_t>(c)] * view.dt[static_cast<std::size_t>(r)];
      y << e;
      largest = std::max(largest, e);
      longest = std::max(longest, x.back());
    }
    QCPGraph* g = line(plot, right, x, y, QPen(s.series[k % 6], s.line), QStringLiteral("dt = %1 s").arg(view.dt[static_cast<std::size_t>(r)]), legend);
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, s.series[k % 6], Qt::white, 4));
  }
  QVector<double> x, y;
  for (double p = 0.0; p <= longest; p += longest / 200.0) {
    x << p;
    y << largest * std::exp(-p);
  }
  line(plot, right, x, y, QPen(s.bound, s.referenceLine, Qt::DashLine), QStringLiteral("e^(-N dt), for comparison"), legend);
  QCPAxis* yAxis = right->axis(QCPAxis::atLeft);
  logScale(yAxis);
  yAxis->setLabel(view.metric);
  yAxis->setRange(std::pow(10.0, std::floor(lo)) / 3.0, largest * 10.0);
  right->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("preview N dt (s)"));
  right->axis(QCPAxis::atBottom)->setRange(0.0, longest * 1.02);
}

std::vector<ReferenceView> referenceViewsOf(const std::vector<CaseView>& entries) {
  std::vector<ReferenceView> views;
  std::vector<std::string> cases;  // in the run's order: their colours
  for (const CaseView& e : entries) {
    const CaseResult& r = *e.result;
    const std::string& caseLabel = r.caseLabel.empty() ? r.label : r.caseLabel;
    const auto known = std::find(cases.begin(), cases.end(), caseLabel);
    const int colour = static_cast<int>(known - cases.begin());
    if (known == cases.end()) cases.push_back(caseLabel);
    if (r.reference.empty() || r.tracking.t.size() == 0) continue;
    const QString reference = QString::fromStdString(r.reference);
    auto view = std::find_if(views.begin(), views.end(), [&](const ReferenceView& v) { return v.reference == reference; });
    if (view == views.end()) view = views.insert(views.end(), ReferenceView{reference, {}, {}});
    CaseView entry = e;
    entry.label = QString::fromStdString(caseLabel);
    view->entries.push_back(entry);
    view->colours.push_back(colour);
  }
  return views;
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

}  // namespace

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

namespace {

/// log-log interpolation of (x, y) at x0 inside the range of x (increasing); NaN outside.
double logInterpolated(const QVector<double>& x, const QVector<double>& y, double x0) {
  for (qsizetype k = 0; k + 1 < x.size(); ++k) {
    if (x0 < x[k] || x0 > x[k + 1]) continue;
    const double f = (std::log(x0) - std::log(x[k])) / (std::log(x[k + 1]) - std::log(x[k]));
    return std::exp(std::log(y[k]) + f * (std::log(y[k + 1]) - std::log(y[k])));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// A log axis rescaled to its data with a margin of `below` and `above` (factors).
void logRange(QCPAxis* axis, double below, double above) {
  logScale(axis);
  axis->rescale();
  const QCPRange r = axis->range();
  axis->setRange(r.lower / below, r.upper * above);
}

/// A text at plot coordinates (x, y) of `rect`.
void labelAt(QCustomPlot& plot, QCPAxisRect* rect, double x, double y, Qt::Alignment anchor, const QString& text) {
  auto* note = new QCPItemText(&plot);
  note->setClipAxisRect(rect);
  note->position->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
  note->position->setCoords(x, y);
  note->setPositionAlignment(anchor);
  note->setFont(styleFont(style().tickSize));
  note->setColor(style().axis);
  note->setText(text);
}

}  // namespace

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

std::optional<RepetitionSweepView> repetitionSweepOf(const std::vector<CaseView>& cases) {
  // As a sweep over identification.repetitions labels its points, or as written ("5% M=10").
  static const QRegularExpression pattern(QStringLiteral("^(.*\\S)\\s+(?:M|repetitions)\\s*=\\s*(\\d+)$"));
  if (cases.empty()) return std::nullopt;
  RepetitionSweepView view;
  view.first = cases.front();
  view.metric = QStringLiteral("RMS of C x - y_d on the window (clean_rms_error)");
  std::vector<std::map<int, std::vector<double>>> byLevel;
  std::vector<std::map<int, std::vector<CaseView>>> entriesByLevel;
  std::set<std::int64_t> runs;
  for (const CaseView& c : cases) {
    const QRegularExpressionMatch match = pattern.match(c.label);
    if (!match.hasMatch() || match.captured(2).toInt() != c.repetitions) return std::nullopt;
    auto level = std::find_if(view.levels.begin(), view.levels.end(), [&](const RepetitionLevel& l) { return l.label == match.captured(1); });
    if (level == view.levels.end()) {
      level = view.levels.insert(view.levels.end(), RepetitionLevel{match.captured(1), {}, {}, {}, {}, {}, 0, {}});
      byLevel.emplace_back();
      entriesByLevel.emplace_back();
    }
    const auto k = static_cast<std::size_t>(level - view.levels.begin());
    std::vector<double>& values = byLevel[k][c.repetitions];
    entriesByLevel[k][c.repetitions].push_back(c);
    runs.insert(c.runId);
    if (c.result->tracking.metrics) {
      values.push_back(c.result->tracking.metrics->cleanRmsError);
    } else {
      ++level->diverged;
    }
  }
  bool swept = false;
  for (std::size_t k = 0; k < view.levels.size(); ++k) {
    RepetitionLevel& level = view.levels[k];
    for (const auto& [M, values] : byLevel[k]) {
      level.M.push_back(M);
      level.error.push_back(values);
      level.entries.push_back(entriesByLevel[k][M]);
      const auto q = [&values](double p) { return values.empty() ? std::numeric_limits<double>::quiet_NaN() : quantile(values, p); };
      level.median.push_back(q(0.5));
      level.lower.push_back(q(0.25));
      level.upper.push_back(q(0.75));
    }
    swept = swept || level.M.size() > 1;
  }
  if (!swept) return std::nullopt;
  view.runs = static_cast<int>(runs.size());
  return view;
}

double repetitionSlope(const RepetitionLevel& level) {
  std::vector<double> x, y;
  for (std::size_t j = 0; j < level.M.size(); ++j) {
    if (!(level.median[j] > 0.0)) continue;
    x.push_back(std::log(static_cast<double>(level.M[j])));
    y.push_back(std::log(level.median[j]));
  }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    mx += x[j] / n;
    my += y[j] / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    sxy += (x[j] - mx) * (y[j] - my);
    sxx += (x[j] - mx) * (x[j] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

void repetitionSweepFigure(QCustomPlot& plot, const RepetitionSweepView& view) {
  const Style& s = style();
  QCPAxisRect* rect = layout(plot, QStringLiteral("Theorem 2 over noise levels: %1, %2 runs (seeds)").arg(view.first.study).arg(view.runs),
                             1, false)[0];
  QCPLegend* legend = legendBelow(plot);
  QSharedPointer<QCPAxisTickerText> ticks(new QCPAxisTickerText);
  int firstM = std::numeric_limits<int>::max(), lastM = 0;
  for (std::size_t k = 0; k < view.levels.size(); ++k) {
    const RepetitionLevel& level = view.levels[k];
    const QColor colour = s.series[k % 6];
    QVector<double> M, median, low, high;
    for (std::size_t j = 0; j < level.M.size(); ++j) {
      if (level.error[j].empty()) continue;
      M << level.M[j];
      median << level.median[j];
      low << level.lower[j];
      high << level.upper[j];
      ticks->addTick(level.M[j], QString::number(level.M[j]));
      firstM = std::min(firstM, level.M[j]);
      lastM = std::max(lastM, level.M[j]);
    }
    if (M.isEmpty()) continue;
    QCPGraph* bottom = line(plot, rect, M, low, QPen(Qt::NoPen), QString(), nullptr);
    QCPGraph* top = line(plot, rect, M, high, QPen(Qt::NoPen), QString(), nullptr);
    top->setBrush(QColor(colour.red(), colour.green(), colour.blue(), 45));
    top->setChannelFillGraph(bottom);
    line(plot, rect, M, median, QPen(colour, s.line), QStringLiteral("%1: median").arg(level.label), legend)
        ->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, colour, Qt::white, 6));
    QVector<double> lawM, law;
    for (int i = 0; i <= 60; ++i) {
      lawM << M.front() * std::pow(M.back() / M.front(), i / 60.0);
      law << median.front() * std::sqrt(M.front() / lawM.back());
    }
    line(plot, rect, lawM, law, QPen(colour, s.referenceLine, Qt::DashLine), QString(), nullptr);
  }
  const QColor grey = s.axis;
  QCPGraph* band = line(plot, rect, {}, {}, QPen(Qt::NoPen), QStringLiteral("quartiles over the runs (band)"), legend);
  band->setBrush(QColor(grey.red(), grey.green(), grey.blue(), 70));
  line(plot, rect, {}, {}, QPen(grey, s.referenceLine, Qt::DashLine),
       QStringLiteral("1/sqrt(M) from the median at M = %1").arg(firstM), legend);
  arrangeLegend(legend);
  QCPAxis* x = rect->axis(QCPAxis::atBottom);
  x->setScaleType(QCPAxis::stLogarithmic);
  x->setTicker(ticks);
  x->setLabel(QStringLiteral("repetitions M (log scale)"));
  if (lastM > 0) x->setRange(firstM / 1.3, lastM * 1.3);
  rect->axis(QCPAxis::atLeft)->setLabel(view.metric);
  logRange(rect->axis(QCPAxis::atLeft), 2.0, 2.0);
}

}  // namespace koopinv::reports
