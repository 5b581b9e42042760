// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A tracking figure read by its pixels, as the report tests check that the desired output is
/// drawn where the stored data says: the colours of reports/base/style.h, the plot area found from
/// the axis lines, and the dashed y_d curve followed column by column.

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <QImage>

namespace koopinv::testing::report_cli {

/// The colour of the axis lines, ticks and labels (reports/base/style.h: axis = 60, 60, 60).
inline bool isAxisGrey(QRgb p) { return std::abs(qRed(p) - 60) <= 12 && std::abs(qGreen(p) - 60) <= 12 && std::abs(qBlue(p) - 60) <= 12; }
/// The desired output y_d is drawn black (dashed); everything else dark is the axis grey
/// (60, 60, 60) or lighter, so "darker than 45 in every channel" is y_d.
inline bool isDesiredBlack(QRgb p) { return qRed(p) < 45 && qGreen(p) < 45 && qBlue(p) < 45; }
/// The measured output y: light blue (86, 180, 233), also where anti-aliased into white or the
/// grey window shading.
inline bool isMeasuredBlue(QRgb p) { return qBlue(p) - qRed(p) > 50 && qGreen(p) - qRed(p) > 30; }

/// The plot area of a one-panel figure: the left axis is the longest vertical run of axis grey,
/// the bottom axis the longest horizontal one. No margin is assumed. The lines are two pixels
/// wide (1 logical pixel at twice the resolution): the first time is at the middle of the left
/// axis line, and the bottom axis line is as long as the plot area is wide.
struct PlotArea {
  double left = 0, right = 0;
  int top = 0, bottom = 0;
  double width() const { return right - left; }
  int height() const { return bottom - top; }
};

inline PlotArea plotArea(const QImage& image) {
  const auto verticalRun = [&](int x, int& top, int& bottom) {
    int longest = 0, run = 0;
    for (int y = 0; y < image.height(); ++y) {
      run = isAxisGrey(image.pixel(x, y)) ? run + 1 : 0;
      if (run > longest) longest = run, bottom = y, top = y - run + 1;
    }
    return longest;
  };
  const auto horizontalRun = [&](int y, int& left, int& right) {
    int longest = 0, run = 0;
    for (int x = 0; x < image.width(); ++x) {
      run = isAxisGrey(image.pixel(x, y)) ? run + 1 : 0;
      if (run > longest) longest = run, right = x, left = x - run + 1;
    }
    return longest;
  };
  PlotArea area;
  int axisColumn = 0, longest = 0;
  for (int x = 0; x < image.width(); ++x) {
    int top = 0, bottom = 0;
    const int run = verticalRun(x, top, bottom);
    if (run > longest) longest = run, axisColumn = x, area.top = top, area.bottom = bottom;
  }
  // The columns of the left axis line: those next to the longest run that are axis grey along
  // it (curves starting at the axis may cross one of them).
  const auto greyAlongAxis = [&](int x) {
    int count = 0;
    for (int y = area.top; y <= area.bottom; ++y) count += isAxisGrey(image.pixel(x, y));
    return count;
  };
  int first = axisColumn, last = axisColumn;
  while (first > 0 && greyAlongAxis(first - 1) >= 0.9 * longest) --first;
  while (last + 1 < image.width() && greyAlongAxis(last + 1) >= 0.9 * longest) ++last;
  area.left = 0.5 * (first + last);
  int axisRow = 0, left = 0, right = 0;
  longest = 0;
  for (int y = 0; y < image.height(); ++y) {
    const int run = horizontalRun(y, left, right);
    if (run > longest) longest = run, axisRow = y;
  }
  // The bottom axis line's top row is the plot area's bottom.
  int upper = axisRow;
  while (upper > 0 && horizontalRun(upper - 1, left, right) >= 0.9 * longest) --upper;
  area.bottom = std::min(area.bottom, upper);
  area.right = area.left + longest;
  return area;
}

/// The y_d curve at one column: its row (sub-pixel), how many pixels gave it, and how far the
/// farthest of them lies from the fitted line (a clean curve: about half its width).
struct CurvePoint {
  int pixels = 0;
  double row = 0.0;
  double spread = 0.0;
};

/// The row of the y_d curve at column x: a least-squares line through the y_d pixels of the
/// columns x - 6 .. x + 6 inside the plot area, evaluated at x. Thirteen columns always hold part
/// of a dash (the dash gaps are about 6 pixels along the curve), and the curve is straight over
/// them to a fraction of a pixel at the slopes of sin(0.1 t). With `near`, only rows within 20
/// of it count: the legend's text is black too, and the legend may lie above the curve.
inline CurvePoint curveRow(const QImage& image, const PlotArea& area, double x, std::optional<double> near = std::nullopt) {
  std::vector<std::pair<double, double>> points;  // (column - x, row)
  const int centre = static_cast<int>(std::lround(x));
  const int top = near ? std::max(area.top + 1, static_cast<int>(*near) - 20) : area.top + 1;
  const int bottom = near ? std::min(area.bottom - 3, static_cast<int>(*near) + 20) : area.bottom - 3;
  for (int c = centre - 6; c <= centre + 6; ++c) {
    if (c <= area.left + 3 || c >= area.right - 1) continue;
    for (int r = top; r < bottom; ++r)
      if (isDesiredBlack(image.pixel(c, r))) points.emplace_back(c - x, r);
  }
  CurvePoint point;
  point.pixels = static_cast<int>(points.size());
  if (points.size() < 6) return point;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [dx, r] : points) n += 1, sx += dx, sy += r, sxx += dx * dx, sxy += dx * r;
  const double det = n * sxx - sx * sx;
  const double slope = std::abs(det) < 1e-9 ? 0.0 : (n * sxy - sx * sy) / det;
  point.row = (sy - slope * sx) / n;  // the intercept at dx = 0
  for (const auto& [dx, r] : points) point.spread = std::max(point.spread, std::abs(r - point.row - slope * dx));
  return point;
}

/// Checks that the y_d curve of a tracking figure over t in [t0, t1] is where `yd` says: the
/// columns of the times from the plot area, the rows from the curve's own rows at `reference`
/// (two times with different y_d, where the curve is alone in its column): a linear axis puts
/// y_d(t) at
///     row(t) = row(a) + (yd(t) - yd(a)) / (yd(b) - yd(a)) (row(b) - row(a)),
/// which needs no margin nor y range. Larger y_d must be higher up (smaller rows).
inline void expectCurveFollows(const QImage& image, double t0, double t1, const std::function<double(double)>& yd,
                        std::pair<double, double> reference, const std::vector<double>& checks, double tolerance) {
  const PlotArea area = plotArea(image);
  ASSERT_GT(area.width(), image.width() / 2) << "no bottom axis found";
  ASSERT_GT(area.height(), image.height() / 2) << "no left axis found";
  const auto column = [&](double t) { return area.left + (t - t0) / (t1 - t0) * area.width(); };
  const CurvePoint a = curveRow(image, area, column(reference.first));
  const CurvePoint b = curveRow(image, area, column(reference.second));
  ASSERT_GE(a.pixels, 6) << "no y_d pixels at t = " << reference.first;
  ASSERT_GE(b.pixels, 6) << "no y_d pixels at t = " << reference.second;
  // The line is 3.2 px wide: every y_d pixel of a reference column lies within a few pixels of
  // the fitted line, or something else black shares the column.
  EXPECT_LT(a.spread, 6.0) << "t = " << reference.first << ": y_d is not alone in its column";
  EXPECT_LT(b.spread, 6.0) << "t = " << reference.second << ": y_d is not alone in its column";
  const double va = yd(reference.first), vb = yd(reference.second);
  // Upwards is larger: the sign of the row difference is opposite to that of the values.
  EXPECT_LT((b.row - a.row) * (vb - va), 0.0) << "y_d is drawn upside down: rows " << a.row << ", " << b.row;
  // The references are far apart on the plot: a curve drawn flat (or not at all) fails here.
  EXPECT_GT(std::abs(b.row - a.row), 0.2 * area.height());
  for (const double t : checks) {
    const double predicted = a.row + (yd(t) - va) / (vb - va) * (b.row - a.row);
    const CurvePoint p = curveRow(image, area, column(t), predicted);
    EXPECT_GE(p.pixels, 6) << "no y_d pixels within 20 rows of row " << predicted << " at t = " << t;
    if (p.pixels < 6) continue;
    EXPECT_NEAR(p.row, predicted, tolerance) << "t = " << t << ", y_d = " << yd(t) << " (plot area " << area.left << ".."
                                             << area.right << " x " << area.top << ".." << area.bottom << ")";
  }
}

}  // namespace koopinv::testing::report_cli
