// SPDX-License-Identifier: GPL-3.0-or-later
// The layout of the paper report's figures, read from the PNGs koopinv draws (`koopinv run
// paper`, real offscreen rendering): the panels found by their axis lines, their ticks, the
// legends' boxes by their border colour (tests/cli/figure_layout_pixels.h).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <QImage>
#include <QJsonObject>

#include "tests/cli/figure_layout_pixels.h"
#include "tests/cli/report_cli.h"
#include "tests/support/images.h"
#include "tests/support/report_files.h"

namespace koopinv::testing::report_cli {
namespace {

using namespace figure_layout;

class FigureLayout : public PaperReport {};

TEST_F(FigureLayout, TheErrorFiguresPanelsShareTheirTimeAxis) {
  // fig2-error is paper-disturbed's: y - y_d above, C x - y_d below, t in [0, 100] in both.
  const QImage image = loadPng(reportFile(QStringLiteral("fig2-error.png")));
  ASSERT_EQ(image.size(), QSize(1600, 1000));
  const std::vector<BottomAxis> axes = bottomAxes(image);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_LT(axes[0].row, image.height() / 2);
  EXPECT_GT(axes[1].row, image.height() / 2);
  // The same plot area's edges: t = 0 and t = 100 at the same columns.
  EXPECT_EQ(axes[0].left, axes[1].left);
  EXPECT_EQ(axes[0].right, axes[1].right);
  // The major ticks (t = 0, 20, ..., 100 less those on the edges) at the same columns, and each
  // at the column its t gives.
  const std::vector<int> upper = majorTicks(image, axes[0]), lower = majorTicks(image, axes[1]);
  ASSERT_GE(upper.size(), 4u);
  EXPECT_EQ(upper, lower);
  const double width = axes[0].right - axes[0].left;
  for (std::size_t k = 0; k < upper.size(); ++k) {
    const double t = 100.0 * (upper[k] + 0.5 - axes[0].left) / width;
    EXPECT_NEAR(t, 20.0 * std::round(t / 20.0), 0.25) << "tick at column " << upper[k];
  }
}

TEST_F(FigureLayout, ANoiseFreeErrorFigureHasOnePanelADisturbedOneTwo) {
  // The premise, from the sidecars: paper-nominal's measured error is its noise-free error,
  // value for value; paper-disturbed's is not.
  const auto sameErrors = [](const QString& sidecar) {
    const auto series = sidecarSeries(jsonObject(readFile(sidecar)));
    return series.size() == 3 && series[1].second == series[2].second;
  };
  ASSERT_TRUE(sameErrors(reportFile(QStringLiteral("fig5-error.json"))));
  ASSERT_FALSE(sameErrors(reportFile(QStringLiteral("fig2-error.json"))));
  EXPECT_EQ(bottomAxes(loadPng(reportFile(QStringLiteral("fig5-error.png")))).size(), 1u);
  EXPECT_EQ(bottomAxes(loadPng(reportFile(QStringLiteral("fig2-error.png")))).size(), 2u);
  // The tracking figures, one panel each, are found as one.
  EXPECT_EQ(bottomAxes(loadPng(reportFile(QStringLiteral("fig4-tracking.png")))).size(), 1u);
}

TEST_F(FigureLayout, TheLegendsOfTheTimeFiguresLieBelowThePlotAreas) {
  // Tracking, error and Monte Carlo figures: every legend box lies below the lowest panel's
  // bottom axis, so that none covers a curve inside the evaluation window.
  for (const char* name : {"fig1-tracking.png", "fig2-error.png", "fig3-monte-carlo.png", "fig4-tracking.png", "fig5-error.png"}) {
    const QImage image = loadPng(reportFile(QString::fromLatin1(name)));
    const std::vector<BottomAxis> axes = bottomAxes(image);
    ASSERT_FALSE(axes.empty()) << name;
    const std::vector<QRect> boxes = legendBoxes(image);
    ASSERT_FALSE(boxes.empty()) << name;  // a box may be found twice, by its two-pixel edges
    for (const QRect& box : boxes) {
      EXPECT_GT(box.top(), axes.back().row) << name << ": legend at y " << box.top() << "-" << box.bottom();
      EXPECT_LT(box.bottom(), image.height()) << name;
    }
  }
}

TEST_F(FigureLayout, SingularValuesBelowTheLogAxisAreMarkedOnItsLowerEdge) {
  // The premise, from the sidecar: paper-nominal's O has rank 2 of 42, and the values the log
  // axis cannot show (it ends a decade below the smallest positive one) are its exact zeros.
  const auto series = sidecarSeries(jsonObject(readFile(reportFile(QStringLiteral("fig6-identification.json")))));
  ASSERT_FALSE(series.empty());
  const std::vector<double>& sv = series[0].second;
  ASSERT_EQ(sv.size(), 42u);
  double smallest = std::numeric_limits<double>::infinity();
  for (double v : sv)
    if (v > 0.0) smallest = std::min(smallest, v);
  int below = 0;
  for (double v : sv) below += !(v >= smallest / 10.0);
  ASSERT_GT(below, 0);
  // The marks: orange (the style's C x colour, drawn nowhere else in the figure) triangles in
  // a band just above the left panel's bottom axis, one group of columns per value.
  const QImage image = loadPng(reportFile(QStringLiteral("fig6-identification.png")));
  const std::vector<BottomAxis> axes = sideBySideAxes(image);
  ASSERT_EQ(axes.size(), 2u);
  const auto orange = [](QRgb p) { return qRed(p) > 150 && qGreen(p) > 40 && qGreen(p) < 170 && qBlue(p) < 110 && qRed(p) - qBlue(p) > 100; };
  // The triangles point down and touch at their wide tops: each row of the band is counted in
  // groups of orange columns, and the row where they are most (near the tips) gives the marks.
  int groups = 0;
  for (int y = axes[0].row - 40; y < axes[0].row; ++y) {
    int inRow = 0;
    bool previous = false;
    for (int x = axes[0].left + 3; x < axes[0].right; ++x) {
      const bool any = orange(image.pixel(x, y));
      inRow += any && !previous;
      previous = any;
    }
    groups = std::max(groups, inRow);
  }
  EXPECT_EQ(groups, below);
}

}  // namespace
}  // namespace koopinv::testing::report_cli
