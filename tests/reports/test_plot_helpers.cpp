// SPDX-License-Identifier: GPL-3.0-or-later
// plot::line (reports/figures/plot_helpers.h): on a raster device a long solid line is stroked
// in strips, and the pixels are those of the line stroked whole by QCustomPlot's own QCPGraph.
// Real QCustomPlot, real offscreen raster painting, as the report draws its PNGs
// (rasterFigure).

#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <QDateTime>
#include <QFile>
#include <QTemporaryDir>
#include <QVector>

#include <qcustomplot.h>

#include "reports/base/figure_export.h"
#include "reports/base/style.h"
#include "reports/figures/plot_helpers.h"
#include "tests/support/images.h"

namespace koopinv::reports {
namespace {

using koopinv::testing::differingPixels;

/// 4,001 samples of a sine with a deterministic ripple: against a range the ripple fills, the
/// line zigzags through the panel in every pixel column, as the measured error of the paper's
/// Figure 2 does.
struct Series {
  QVector<double> t, y;
};

Series noisy(double amplitude) {
  Series s;
  for (int k = 0; k <= 4000; ++k) {
    s.t << 0.0125 * k;
    s.y << std::sin(0.2 * s.t.back()) + amplitude * std::sin(2.399963 * k) * std::cos(0.7 * k * k);
  }
  return s;
}

/// A one-panel figure with `series` drawn by plot::line (strips) or by a plain QCPGraph, at
/// half the report's size (800 x 500 pixels: the whole line costs seconds at full size).
QImage drawn(const Series& series, const QPen& pen, bool plain) {
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  QCPAxisRect* rect = plot::layout(plot, QStringLiteral("strips"), 1, false)[0];
  if (plain) {
    QCPGraph* graph = plot.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    graph->setData(series.t, series.y, true);
    graph->setPen(pen);
    graph->setAdaptiveSampling(true);
  } else {
    plot::line(plot, rect, series.t, series.y, pen, QStringLiteral("y"), nullptr);
  }
  rect->axis(QCPAxis::atBottom)->setRange(series.t.front(), series.t.back());
  rect->axis(QCPAxis::atLeft)->setRange(-1.3, 1.3);
  QImage image;
  rasterFigure(plot, image, style().pngSize / 2);
  return image;
}

TEST(Line, StripsDrawThePixelsOfTheWholeLine) {
  const Series ripple = noisy(0.6), small = noisy(0.05);
  Series gap = ripple;  // a NaN splits the line: two runs, each in strips
  gap.y[4000] = std::nan("");
  // The style's widths (thin 0.8, the 1.6 of most curves), a wide one, and a round join.
  QPen round(QColor(0, 114, 178), 2.5);
  round.setJoinStyle(Qt::RoundJoin);
  round.setCapStyle(Qt::RoundCap);
  const std::vector<std::pair<const Series*, QPen>> cases{
      {&ripple, QPen(style().measured, style().thinLine)}, {&small, QPen(style().clean, style().line)},
      {&gap, QPen(style().measured, style().thinLine)},    {&small, QPen(QColor(204, 121, 167), 4.0)},
      {&small, round}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const QImage whole = drawn(*cases[i].first, cases[i].second, true);
    const QImage strips = drawn(*cases[i].first, cases[i].second, false);
    EXPECT_EQ(differingPixels(strips, whole), 0) << "case " << i;
  }
  // The comparison sees a change: the same line a tenth of a pen width thicker.
  EXPECT_GT(differingPixels(drawn(small, QPen(style().clean, style().line * 1.1), false),
                            drawn(small, QPen(style().clean, style().line), true)), 1000);
}

TEST(Line, VectorOutputIsOnePolylineAsBefore) {
  // PDFs (vectors) are not drawn in strips: the figure's PDF of a plot::line and of a plain
  // QCPGraph are the same bytes.
  const Series ripple = noisy(0.6);
  const auto pdf = [&](bool plain) {
    QCustomPlot plot;
    plot.resize(style().logicalSize);
    QCPAxisRect* rect = plot::layout(plot, QStringLiteral("strips"), 1, false)[0];
    const QPen pen(style().clean, style().line);
    if (plain) {
      QCPGraph* graph = plot.addGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
      graph->setData(ripple.t, ripple.y, true);
      graph->setPen(pen);
      graph->setAdaptiveSampling(true);
    } else {
      plot::line(plot, rect, ripple.t, ripple.y, pen, QStringLiteral("y"), nullptr);
    }
    rect->axis(QCPAxis::atBottom)->setRange(ripple.t.front(), ripple.t.back());
    rect->axis(QCPAxis::atLeft)->setRange(-1.3, 1.3);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("f.pdf"));
    savePdf(plot, path, style().logicalSize, QStringLiteral("strips"), QDateTime(QDate(2026, 1, 2), QTime(3, 4, 5), Qt::UTC));
    QFile file(path);
    EXPECT_TRUE(file.open(QIODevice::ReadOnly));
    return file.readAll();
  };
  EXPECT_EQ(pdf(false), pdf(true));
}

}  // namespace
}  // namespace koopinv::reports
