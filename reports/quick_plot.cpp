// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/quick_plot.h"

#include <algorithm>
#include <cmath>

#include <QImage>
#include <qcustomplot.h>

#include "reports/base/figure_export.h"
#include "reports/base/style.h"
#include "reports/figures/plot_helpers.h"

namespace koopinv::reports {
namespace {

/// The pen of curve i: the report's colours for y_d, y, C x and u, the series palette otherwise.
QPen curvePen(const QString& name, int i) {
  const Style& s = style();
  if (name == QLatin1String("y_d")) return QPen(s.desired, s.referenceLine, Qt::DashLine);
  if (name == QLatin1String("y")) return QPen(s.measured, s.thinLine);
  if (name == QLatin1String("y_clean")) return QPen(s.clean, s.line);
  if (name == QLatin1String("u")) return QPen(s.input, s.line);
  constexpr int colours = static_cast<int>(std::extent_v<decltype(Style::series)>);
  return QPen(s.series[i % colours], s.line);
}

/// Draws `curves` (those of one panel) into `rect` with its legend, the window shaded.
void drawPanel(QCustomPlot& figure, QCPAxisRect* rect, const QuickPlot& plot, const std::vector<const QuickPlot::Curve*>& curves,
               const QString& yLabel) {
  plot::shadeWindow(figure, rect, plot.windowBegin, plot.windowEnd);
  QCPLegend* legend = plot::legendIn(figure, rect, Qt::AlignTop | Qt::AlignRight);
  const QVector<double> t = plot::toVector(plot.t);
  double magnitude = 0.0;
  for (const QuickPlot::Curve* c : curves)
    magnitude = std::max(magnitude, plot::windowMagnitude(plot.t, c->values, plot.t(0), plot.t(plot.t.size() - 1)));
  if (!(magnitude > 0.0)) magnitude = 1.0;
  int i = 0;
  for (const QuickPlot::Curve* c : curves)
    plot::line(figure, rect, t, plot::clamped(c->values, 4 * magnitude), curvePen(c->name, i++), c->name, legend);
  rect->axis(QCPAxis::atBottom)->setLabel(QStringLiteral("t (s)"));
  rect->axis(QCPAxis::atBottom)->setRange(plot.t(0), plot.t(plot.t.size() - 1));
  rect->axis(QCPAxis::atLeft)->setLabel(yLabel);
  rect->axis(QCPAxis::atLeft)->setRange(-1.1 * magnitude, 1.1 * magnitude);
}

}  // namespace

QByteArray quickPlotBytes(const QuickPlot& plot, QuickPlotFormat format) {
  if (plot.t.size() < 2 || plot.curves.empty()) return {};
  std::vector<const QuickPlot::Curve*> values, errors;
  for (const QuickPlot::Curve& c : plot.curves) (c.error ? errors : values).push_back(&c);
  const int panels = (values.empty() ? 0 : 1) + (errors.empty() ? 0 : 1);
  QCustomPlot figure;
  const Style& s = style();
  figure.resize(s.logicalSize);
  const std::vector<QCPAxisRect*> rects = plot::layout(figure, plot.title, panels, true);
  std::size_t next = 0;
  if (!values.empty()) drawPanel(figure, rects[next++], plot, values, QString());
  if (!errors.empty()) drawPanel(figure, rects[next], plot, errors, QStringLiteral("error"));
  if (format == QuickPlotFormat::pdf) return plotPdf(figure, s.logicalSize, plot.title, plot.created);
  QImage image;
  rasterFigure(figure, image, s.pngSize);
  return encodePng(image);
}

}  // namespace koopinv::reports
