// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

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

QCPLegend* legendIn(QCustomPlot& plot, QCPAxisRect* rect, Qt::Alignment where) {
  const Style& s = style();
  auto* legend = new QCPLegend;
  rect->insetLayout()->addElement(legend, where);
  legend->setLayer(QStringLiteral("legend"));
  legend->setFont(styleFont(s.legendSize));
  legend->setBrush(QColor(255, 255, 255, 235));
  legend->setBorderPen(QPen(s.grid.darker(120), 1));
  legend->setIconSize(24, 10);
  (void)plot;
  return legend;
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

/// Symmetric y range covering |values| over the window (the start transient may leave it).
double windowMagnitude(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < t.size(); ++k)
    if (t(k) >= begin - 1e-9 && t(k) <= end + 1e-9 && std::isfinite(values(k))) m = std::max(m, std::abs(values(k)));
  return m > 0.0 ? m : 1.0;
}

void timeAxis(QCPAxisRect* rect, const Tracking& tracking) {
  rect->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("t (s)"));
  if (tracking.t.size() > 1) rect->axis(QCPAxis::atBottom)->setRange(tracking.t(0), tracking.t(tracking.t.size() - 1));
}

QString windowText(const CaseView& view) {
  return QStringLiteral("evaluation window [%1, %2] s").arg(view.windowBegin).arg(view.windowEnd);
}

}  // namespace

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
    if (c.result->tracking.metrics) byM[c.repetitions].push_back(c.result->tracking.metrics->max_abs_error);
  auto* boxes = new QCPStatisticalBox(right->axis(QCPAxis::atBottom), right->axis(QCPAxis::atLeft));
  boxes->setPen(QPen(s.input, 1.2));
  boxes->setBrush(QColor(s.input.red(), s.input.green(), s.input.blue(), 60));
  boxes->setMedianPen(QPen(s.clean, 2));
  boxes->setWhiskerPen(QPen(s.input, 1.0, Qt::SolidLine));
  boxes->setWidth(0.08);
  const auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  QVector<double> lawKeys, lawValues;
  double firstMedian = 0.0;
  int firstM = 0;
  QSharedPointer<QCPAxisTickerLog> logTicker(new QCPAxisTickerLog);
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
  right->axis(QCPAxis::atLeft)->setScaleType(QCPAxis::stLogarithmic);
  right->axis(QCPAxis::atLeft)->setTicker(logTicker);
  right->axis(QCPAxis::atLeft)->setNumberFormat(QStringLiteral("eb"));
  right->axis(QCPAxis::atLeft)->setNumberPrecision(0);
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
  y->setScaleType(QCPAxis::stLogarithmic);
  y->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  y->setNumberFormat(QStringLiteral("eb"));
  y->setNumberPrecision(0);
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
    view.error(row, col) = c.result->tracking.metrics->max_abs_error;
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
  yAxis->setScaleType(QCPAxis::stLogarithmic);
  yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  yAxis->setNumberFormat(QStringLiteral("eb"));
  yAxis->setNumberPrecision(0);
  yAxis->setLabel(view.metric);
  yAxis->setRange(std::pow(10.0, std::floor(lo)) / 3.0, largest * 10.0);
  right->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("preview N dt (s)"));
  right->axis(QCPAxis::atBottom)->setRange(0.0, longest * 1.02);
}

}  // namespace koopinv::reports
