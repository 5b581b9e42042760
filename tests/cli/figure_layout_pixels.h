// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A figure's layout read from its PNG: the panels found by their axis lines (the axis grey of
/// reports/base/style.h), the major ticks on a bottom axis, and the box of the legend found by
/// its border colour.

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <vector>

#include <QColor>
#include <QImage>
#include <QRect>

#include "tests/cli/tracking_figure_pixels.h"

namespace koopinv::testing::figure_layout {

using report_cli::isAxisGrey;

/// One panel's bottom axis line: its top row and the columns it spans (the plot area's left
/// and right edges, the left axis line included).
struct BottomAxis {
  int row = 0;
  int left = 0, right = 0;
};

/// The longest run of axis grey in row y: [left, right].
inline int longestRun(const QImage& image, int y, int& left, int& right) {
  int longest = 0, run = 0;
  for (int x = 0; x < image.width(); ++x) {
    run = isAxisGrey(image.pixel(x, y)) ? run + 1 : 0;
    if (run > longest) longest = run, right = x, left = x - run + 1;
  }
  return longest;
}

/// The bottom axes of a figure, top to bottom: the rows of which more than a third of the
/// pixels are axis grey, in runs of at least an eighth of the width (nothing else in a koopinv
/// figure is: the title's row is grey in many short runs, ticks are short),
/// consecutive rows taken as one line (it is two device pixels thick). A curve clipped at the
/// plot area's bottom edge may cover the line in places: the line spans from its first to its
/// last grey pixel.
inline std::vector<BottomAxis> bottomAxes(const QImage& image) {
  std::vector<BottomAxis> axes;
  int previous = -2;
  for (int y = 0; y < image.height(); ++y) {
    int count = 0, left = -1, right = -1;
    for (int x = 0; x < image.width(); ++x)
      if (isAxisGrey(image.pixel(x, y))) {
        ++count;
        if (left < 0) left = x;
        right = x;
      }
    int runLeft = 0, runRight = 0;
    if (count <= image.width() / 3 || longestRun(image, y, runLeft, runRight) < image.width() / 8) continue;
    if (y != previous + 1) axes.push_back({y, left, right});
    previous = y;
  }
  return axes;
}

/// The bottom axes of a figure whose panels are side by side: the runs longer than a sixth of
/// the width in the row of the longest one.
inline std::vector<BottomAxis> sideBySideAxes(const QImage& image) {
  int best = 0, bestRow = 0;
  for (int y = 0; y < image.height(); ++y) {
    int left = 0, right = 0;
    const int run = longestRun(image, y, left, right);
    if (run > best) best = run, bestRow = y;
  }
  std::vector<BottomAxis> axes;
  int run = 0;
  for (int x = 0; x <= image.width(); ++x) {
    if (x < image.width() && isAxisGrey(image.pixel(x, bestRow))) {
      ++run;
      continue;
    }
    if (run > image.width() / 6) axes.push_back({bestRow, x - run, x - 1});
    run = 0;
  }
  return axes;
}

/// The columns of the major ticks on a bottom axis: the ticks point into the plot area (5
/// logical pixels, 10 device pixels; the minor ticks 2), so a column whose 8 pixels above the
/// axis line are all axis grey holds one. A tick two pixels wide gives its left column.
inline std::vector<int> majorTicks(const QImage& image, const BottomAxis& axis) {
  std::vector<int> ticks;
  for (int x = axis.left + 3; x < axis.right; ++x) {
    bool tick = true;
    for (int y = axis.row - 8; y < axis.row && tick; ++y) tick = y >= 0 && isAxisGrey(image.pixel(x, y));
    if (tick && (ticks.empty() || ticks.back() < x - 1)) ticks.push_back(x);
  }
  return ticks;
}

/// The legends' border colour (reports/figures/plot_helpers.cpp, styledLegend: the grid's grey
/// darkened by 120).
inline QRgb legendBorder() { return QColor(220, 220, 220).darker(120).rgb(); }

/// The boxes of the legends: the rows of the border colour in runs of at least 60 pixels (the
/// top and bottom edges of a box; antialiased curves do not give such runs of one exact grey),
/// paired top with bottom by their columns.
inline std::vector<QRect> legendBoxes(const QImage& image) {
  struct Edge {
    int row, left, right;
  };
  std::vector<Edge> edges;
  for (int y = 0; y < image.height(); ++y) {
    int run = 0;
    for (int x = 0; x <= image.width(); ++x) {
      if (x < image.width() && (image.pixel(x, y) & 0xffffff) == (legendBorder() & 0xffffff)) {
        ++run;
        continue;
      }
      if (run >= 60) {
        const Edge e{y, x - run, x - 1};
        // One edge is two device pixels thick: the second row joins the first.
        const bool thick = !edges.empty() && edges.back().row == y - 1 && edges.back().left == e.left && edges.back().right == e.right;
        if (!thick) edges.push_back(e);
      }
      run = 0;
    }
  }
  std::vector<QRect> boxes;
  std::vector<bool> used(edges.size(), false);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (used[i]) continue;
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      if (used[j] || std::abs(edges[j].left - edges[i].left) > 1 || std::abs(edges[j].right - edges[i].right) > 1) continue;
      boxes.push_back(QRect(QPoint(edges[i].left, edges[i].row), QPoint(edges[i].right, edges[j].row + 1)));
      used[i] = used[j] = true;
      break;
    }
  }
  return boxes;
}

}  // namespace koopinv::testing::figure_layout
