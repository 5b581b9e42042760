// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// An input figure (reports/figures/figures.h, inputFigure) read by its pixels: the plot area
/// found from the axis lines (tracking_figure_pixels.h), the input curve in the style's input
/// colour, and the dashed mark of y_d's start in y_d's black. The value axis spans
/// [lo - 0.08 (hi - lo), hi + 0.3 (hi - lo)] for inputs between lo and hi (plot::inputRange), so
/// the curve's top and bottom rows say which values were drawn.

#include <algorithm>
#include <cmath>
#include <optional>

#include <QImage>
#include <QRect>

#include "tests/cli/tracking_figure_pixels.h"

namespace koopinv::testing::report_cli {

/// The input u: (0, 114, 178) (reports/base/style.h), the curve's core pixels.
inline bool isInputBlue(QRgb p) { return std::abs(qRed(p) - 0) <= 40 && std::abs(qGreen(p) - 114) <= 40 && std::abs(qBlue(p) - 178) <= 40; }

/// The rows where the input curve is highest and lowest inside the plot area.
struct CurveExtent {
  int top = -1, bottom = -1;
};

inline CurveExtent inputCurveExtent(const QImage& image, const PlotArea& area) {
  CurveExtent extent;
  for (int y = area.top + 1; y < area.bottom; ++y)
    for (int x = static_cast<int>(area.left) + 3; x < static_cast<int>(area.right) - 1; ++x) {
      if (!isInputBlue(image.pixel(x, y))) continue;
      if (extent.top < 0) extent.top = y;
      extent.bottom = y;
      break;
    }
  return extent;
}

/// The row (sub-pixel) of the value v when the curve's values span [lo, hi].
inline double inputRow(const PlotArea& area, double lo, double hi, double v) {
  const double span = hi - lo > 0.0 ? hi - lo : 1.0;
  const double lower = lo - 0.08 * span, upper = hi + 0.3 * span;
  return area.top + (upper - v) / (upper - lower) * area.height();
}

/// The column (sub-pixel, the mean of the columns) of the dashed black vertical line: the
/// columns of the plot area of which at least a third of the rows are y_d black. Nothing when
/// there is none.
inline std::optional<double> markColumn(const QImage& image, const PlotArea& area) {
  double sum = 0.0;
  int columns = 0;
  for (int x = static_cast<int>(area.left) + 3; x < static_cast<int>(area.right) - 1; ++x) {
    int black = 0;
    for (int y = area.top + 1; y < area.bottom; ++y) black += isDesiredBlack(image.pixel(x, y));
    if (black * 3 >= area.height()) {
      sum += x;
      ++columns;
    }
  }
  if (columns == 0) return std::nullopt;
  return sum / columns;
}

/// The plot area of a one-panel figure drawn scaled into a page (report.pdf), where the axis
/// lines fall between pixels and poppler blends them into two lighter rows or columns: their
/// pixels are a neutral grey darker than the grid (220) and the window's shading (230). The left
/// axis is the longest vertical run of them, the bottom axis the longest horizontal one.
inline PlotArea blendedPlotArea(const QImage& image) {
  const auto axisLike = [&](int x, int y) {
    const QRgb p = image.pixel(x, y);
    const int hi = std::max({qRed(p), qGreen(p), qBlue(p)}), lo = std::min({qRed(p), qGreen(p), qBlue(p)});
    return hi - lo < 20 && hi < 180;
  };
  PlotArea area;
  int longest = 0;
  for (int x = 0; x < image.width(); ++x)
    for (int y = 0, run = 0; y < image.height(); ++y) {
      run = axisLike(x, y) ? run + 1 : 0;
      if (run > longest) longest = run, area.left = x, area.bottom = y, area.top = y - run + 1;
    }
  longest = 0;
  int axisRow = area.bottom;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0, run = 0; x < image.width(); ++x) {
      run = axisLike(x, y) ? run + 1 : 0;
      if (run > longest) longest = run, area.right = x, axisRow = y;
    }
  area.bottom = std::min(area.bottom, axisRow);
  return area;
}

/// The column of time t on a time axis from t0 to t1.
inline double timeColumn(const PlotArea& area, double t0, double t1, double t) { return area.left + (t - t0) / (t1 - t0) * area.width(); }

}  // namespace koopinv::testing::report_cli
