// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/figures/plot_helpers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reports/base/style.h"

namespace koopinv::reports::plot {
namespace {

/// Device pixels per strip, and the fewest points a line must have to be drawn in strips.
/// Measured on the measured error of the paper's Figure 2 (10,001 noisy points, the PNG at
/// 1600 x 1000): strips of 4, 6, 8 and 12 device pixels took about 84, 75, 74 and 93 ms of
/// CPU, the whole line 560 ms.
constexpr double kStripPixels = 6.0;
constexpr qsizetype kStripPoints = 256;

/// The run p[0..n) of a line, in columns of kStripPixels device pixels, each clipped to its
/// columns and stroked from the last point left of them to the first point right of them, a
/// margin beyond its edges. A square cap reaches w / sqrt(2) from its end and a bevel or round
/// join w / 2 from its point (w the pen's width), so with a margin of 3 w / 4 and half a device
/// pixel every segment whose stroke reaches the columns is in the piece, and the ends of the
/// piece (cut where the whole line has a join) fall outside them: each pixel is covered by the
/// outline that covers it when the line is stroked whole, and the paper's PNGs come out byte
/// for byte as the whole lines drew them. `p` is in increasing x; the painter's transform a
/// scale and translation.
void drawInStrips(QCPPainter* painter, const QPointF* p, qsizetype n) {
  const QTransform m = painter->combinedTransform();
  const double scale = m.m11(), shift = m.dx();  // device x = scale x + shift
  const double margin = 0.75 * painter->pen().widthF() + 0.5 / scale;
  const QRectF clip = painter->clipBoundingRect();
  const double from = std::max(p[0].x() - margin, clip.left()), to = std::min(p[n - 1].x() + margin, clip.right());
  qsizetype first = 0;
  for (double left = std::floor((scale * from + shift) / kStripPixels) * kStripPixels; left < scale * to + shift; left += kStripPixels) {
    const double l = (left - shift) / scale, r = (left + kStripPixels - shift) / scale;
    while (first + 1 < n && p[first + 1].x() <= l - margin) ++first;
    qsizetype last = first;
    while (last + 1 < n && p[last].x() < r + margin) ++last;
    painter->save();
    painter->setClipRect(QRectF(l, clip.top(), r - l, clip.height()), Qt::IntersectClip);
    painter->drawPolyline(p + first, static_cast<int>(last - first + 1));
    painter->restore();
  }
}

/// A graph whose long solid lines are painted in strips on raster devices (drawInStrips);
/// everything else as QCPGraph paints it.
///
/// Why: Qt's antialiasing rasteriser keeps the cells of each pixel row in a list sorted by x
/// and walks it for every cell it adds, so a stroke whose outline crosses a row many times
/// costs time quadratic in those crossings. A noisy series against a range the noise fills
/// (adaptive sampling leaves each pixel column's first, lowest, highest and last value: the
/// line zigzags across the panel in every column) is such a stroke.
class StripGraph : public QCPGraph {
 public:
  StripGraph(QCPAxis* key, QCPAxis* value) : QCPGraph(key, value) {}

 protected:
  void drawLinePlot(QCPPainter* painter, const QVector<QPointF>& lines) const override {
    const QPen pen = painter->pen();
    const bool strips = !painter->modes().testFlag(QCPPainter::pmVectorized) && painter->hasClipping() &&
                        pen.style() == Qt::SolidLine && !pen.isCosmetic() && !qFuzzyCompare(pen.widthF(), 1.0) &&
                        (pen.joinStyle() == Qt::BevelJoin || pen.joinStyle() == Qt::RoundJoin) &&
                        painter->combinedTransform().type() <= QTransform::TxScale && painter->combinedTransform().m11() > 0.0;
    if (!strips || lines.size() < kStripPoints) {
      QCPGraph::drawLinePlot(painter, lines);
      return;
    }
    if (pen.color().alpha() == 0) return;
    applyDefaultAntialiasingHint(painter);
    // Non-finite points are gaps, as QCPGraph draws them.
    qsizetype start = 0;
    for (qsizetype i = 0; i <= lines.size(); ++i) {
      if (i < lines.size() && std::isfinite(lines[i].x()) && std::isfinite(lines[i].y())) continue;
      const QPointF* run = lines.constData() + start;
      const qsizetype n = i - start;
      start = i + 1;
      if (n < kStripPoints || !std::is_sorted(run, run + n, [](const QPointF& a, const QPointF& b) { return a.x() < b.x(); })) {
        painter->drawPolyline(run, static_cast<int>(n));
      } else {
        drawInStrips(painter, run, n);
      }
    }
  }
};

}  // namespace

QVector<double> toVector(const Eigen::RowVectorXd& values) {
  return QVector<double>(values.data(), values.data() + values.size());
}

QVector<double> clamped(const Eigen::RowVectorXd& values, double limit) {
  QVector<double> v = toVector(values);
  for (double& x : v) x = std::clamp(x, -limit, limit);
  return v;
}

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
  // Stacked panels share their time axis: one left and one right margin for all (the widest
  // tick labels' decide), so the same t is at the same pixel column in every panel.
  QCPMarginGroup* margins = stacked && panels > 1 ? new QCPMarginGroup(&plot) : nullptr;
  for (int i = 0; i < panels; ++i) {
    auto* rect = new QCPAxisRect(&plot);
    if (stacked) {
      grid->addElement(i, 0, rect);
    } else {
      grid->addElement(0, i, rect);
    }
    if (margins) rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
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

void logScale(QCPAxis* axis) {
  axis->setScaleType(QCPAxis::stLogarithmic);
  axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  axis->setNumberFormat(QStringLiteral("eb"));
  axis->setNumberPrecision(0);
}

QCPGraph* line(QCustomPlot& plot, QCPAxisRect* rect, const QVector<double>& x, const QVector<double>& y,
               const QPen& pen, const QString& name, QCPLegend* legend) {
  (void)plot;  // the graph registers itself with the axes' plot
  QCPGraph* graph = new StripGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
  graph->setData(x, y, true);
  graph->setPen(pen);
  graph->setName(name);
  // Adaptive sampling keeps each pixel column's extremes: the picture of every point, faster.
  graph->setAdaptiveSampling(true);
  if (legend) graph->addToLegend(legend);
  return graph;
}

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

double windowMax(const Eigen::RowVectorXd& t, const Eigen::RowVectorXd& values, double begin, double end) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < t.size() && k < values.size(); ++k)
    if (t(k) >= begin - 1e-9 && t(k) <= end + 1e-9 && std::isfinite(values(k))) m = std::max(m, std::abs(values(k)));
  return m;
}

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

QPen casePen(int i) {
  const Style& s = style();
  constexpr int colours = static_cast<int>(std::extent_v<decltype(Style::cases)>);
  QPen pen(s.cases[i % colours], s.line);
  if ((i / colours) % 2 == 1) pen.setStyle(Qt::DashLine);
  return pen;
}

QString divergenceText(const Tracking& tracking) {
  return QStringLiteral("diverged at t = %1").arg(tracking.divergedAt, 0, 'f', 1);
}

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

void referenceStartMark(QCustomPlot& plot, QCPAxisRect* rect, double start) {
  verticalMark(plot, rect, start, QPen(style().desired, style().referenceLine, Qt::DashLine));
}

QString referenceStartText(double start) {
  return QStringLiteral("dashed: y_d starts to move at t = %1 s; u before it is the preview").arg(start);
}

QCPRange inputRange(double lo, double hi) {
  const double span = hi - lo > 0.0 ? hi - lo : 1.0;
  return QCPRange(lo - 0.08 * span, hi + 0.3 * span);
}

const CaseView& longestEntry(const ReferenceView& view) {
  return *std::max_element(view.entries.begin(), view.entries.end(), [](const CaseView& a, const CaseView& b) {
    return a.result->tracking.t.size() < b.result->tracking.t.size();
  });
}

QString entryName(const CaseView& entry) {
  const Tracking& tr = entry.result->tracking;
  return tr.diverged ? QStringLiteral("%1 (%2)").arg(entry.label, divergenceText(tr)) : entry.label;
}

double logInterpolated(const QVector<double>& x, const QVector<double>& y, double x0) {
  for (qsizetype k = 0; k + 1 < x.size(); ++k) {
    if (x0 < x[k] || x0 > x[k + 1]) continue;
    const double f = (std::log(x0) - std::log(x[k])) / (std::log(x[k + 1]) - std::log(x[k]));
    return std::exp(std::log(y[k]) + f * (std::log(y[k + 1]) - std::log(y[k])));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void logRange(QCPAxis* axis, double below, double above) {
  logScale(axis);
  axis->rescale();
  const QCPRange r = axis->range();
  axis->setRange(r.lower / below, r.upper * above);
}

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

}  // namespace koopinv::reports::plot
