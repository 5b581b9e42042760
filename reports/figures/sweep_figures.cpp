// SPDX-License-Identifier: GPL-3.0-or-later
// The figures over a grid of cases: the error over (N, dt) (Theorem 1), and against the
// repetitions M per noise level (Theorem 2).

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
