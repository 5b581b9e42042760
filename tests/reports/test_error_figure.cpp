// SPDX-License-Identifier: GPL-3.0-or-later
// errorFigure (reports/figures/time_figures.cpp) on hand-built trackings, read from the
// QCustomPlot it lays out: one panel when the tracking had no output noise (y is C x value for
// value), two otherwise; the note on the start transient only when the error before the window
// leaves the panel's range.

#include <cmath>

#include <gtest/gtest.h>

#include <qcustomplot.h>

#include "reports/base/style.h"
#include "reports/figures/figures.h"

namespace koopinv::reports {
namespace {

/// 301 points on t in [0, 30], the window [10, 30]: y_d = sin(0.3 t), C x - y_d a small ripple
/// plus (with `transient`) a start transient 100 times larger that has died out by t = 10; y = C
/// x plus a ripple standing in for output noise (with `noise`), else y = C x exactly.
CaseResult tracked(bool transient, bool noise) {
  CaseResult r;
  r.label = "default";
  Tracking& tr = r.tracking;
  const int n = 301;
  tr.t.resize(n);
  tr.yd.resize(n);
  tr.u.resize(n);
  tr.y.resize(n);
  tr.yClean.resize(n);
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    tr.t(k) = t;
    tr.yd(k) = std::sin(0.3 * t);
    tr.yClean(k) = tr.yd(k) + 1e-3 * std::sin(0.5 * t) + (transient ? 0.1 * std::exp(-t) : 0.0);
    tr.y(k) = tr.yClean(k) + (noise ? 0.02 * std::sin(7.0 * t) : 0.0);
    tr.u(k) = std::cos(0.3 * t);
  }
  return r;
}

struct Drawn {
  int panels = 0;
  QStringList notes;
};

Drawn drawn(const CaseResult& result) {
  CaseView view;
  view.study = QStringLiteral("unit-study");
  view.runId = 7;
  view.seed = 1;
  view.label = QStringLiteral("default");
  view.result = &result;
  view.windowBegin = 10.0;
  view.windowEnd = 30.0;
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  errorFigure(plot, view, 0.05);
  plot.replot();
  Drawn d;
  d.panels = static_cast<int>(plot.axisRects().size());
  for (int i = 0; i < plot.itemCount(); ++i)
    if (auto* text = qobject_cast<QCPItemText*>(plot.item(i))) d.notes << text->text();
  return d;
}

bool mentionsTransient(const Drawn& d) { return d.notes.join(QLatin1Char('\n')).contains(QStringLiteral("transient")); }

TEST(ErrorFigure, OnePanelWithoutOutputNoiseTwoWithIt) {
  EXPECT_EQ(drawn(tracked(true, false)).panels, 1);
  EXPECT_EQ(drawn(tracked(false, false)).panels, 1);
  EXPECT_EQ(drawn(tracked(true, true)).panels, 2);
  EXPECT_EQ(drawn(tracked(false, true)).panels, 2);
}

TEST(ErrorFigure, TheTransientIsNotedOnlyWhenItLeavesTheRange) {
  // The window's note always; the transient's only when the error before the window leaves the
  // range (1.6 times the window's largest error here, the bound being far above it).
  for (const bool noise : {false, true}) {
    const Drawn with = drawn(tracked(true, noise)), without = drawn(tracked(false, noise));
    EXPECT_TRUE(mentionsTransient(with)) << "noise " << noise << ": " << with.notes.join(QStringLiteral(" | ")).toStdString();
    EXPECT_FALSE(mentionsTransient(without)) << "noise " << noise << ": " << without.notes.join(QStringLiteral(" | ")).toStdString();
    EXPECT_TRUE(without.notes.join(QLatin1Char('\n')).contains(QStringLiteral("evaluation window [10, 30] s")));
  }
}

}  // namespace
}  // namespace koopinv::reports
