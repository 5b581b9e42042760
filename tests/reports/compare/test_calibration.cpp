// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration of kDefaultTolerance (reports/compare/figure_comparison.h) on the project's
// own figures: real QCustomPlot rendering of the paper's Figure 1, Figure 2 and the
// diagnostics, from a real run of paper-disturbed, drawn again with the rendering or the data
// changed. ctest -R Calibration -V prints the measured RMS values, the table of the header.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <QPainter>
#include <QTemporaryDir>

#include <qcustomplot.h>

#include "app/study/study_file.h"
#include "core/study.h"
#include "reports/compare/figure_comparison.h"
#include "reports/base/figure_export.h"
#include "reports/figures/figures.h"
#include "reports/base/style.h"

namespace koopinv::reports {
namespace {

/// The paper's Figure 1 (tracking of paper-disturbed, seed 1), computed as `koopinv run` does.
const CaseResult& disturbedRun() {
  static const CaseResult result = [] {
    const app::LoadedStudy loaded = app::loadStudy(QStringLiteral("paper-disturbed"));
    return runCase(loaded.study.cases.at(0), loaded.study.seed).front();
  }();
  return result;
}

const CaseSpec& disturbedSpec() {
  static const CaseSpec spec = app::loadStudy(QStringLiteral("paper-disturbed")).study.cases.at(0);
  return spec;
}

CaseView viewOf(const CaseResult& result) {
  const CaseSpec& spec = disturbedSpec();
  return {QStringLiteral("paper-disturbed"), 2, 1, QStringLiteral("default"), &result, spec.tracking.windowBegin,
          spec.tracking.windowEnd, spec.op.N, spec.op.dt, spec.identification.repetitions};
}

/// A figure drawn as savePng draws it (the logical size at device pixel ratio 2: 1600 x 1000);
/// `tweak` changes the plot after the figure function has built it.
QImage drawn(const std::function<void(QCustomPlot&)>& figure, const std::function<void(QCustomPlot&)>& tweak = {}) {
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  figure(plot);
  if (tweak) tweak(plot);
  const QImage image = plot.toPixmap(style().pngSize.width() / 2, style().pngSize.height() / 2, 2.0).toImage();
  EXPECT_EQ(image.size(), style().pngSize);
  return image;
}

/// One physical pixel (half a logical one) on the y axis of axis rect `rect` of a laid-out plot,
/// as a difference of values (linear axis) or as a factor (logarithmic axis).
double pixelStep(QCustomPlot& plot, int rect) {
  plot.toPixmap(style().pngSize.width() / 2, style().pngSize.height() / 2, 2.0);
  QCPAxis* axis = plot.axisRect(rect)->axis(QCPAxis::atLeft);
  const double a = axis->pixelToCoord(200.0), b = axis->pixelToCoord(200.5);
  return axis->scaleType() == QCPAxis::stLogarithmic ? a / b : std::abs(a - b);
}

QCPRange yRange(QCustomPlot& plot, int rect) { return plot.axisRect(rect)->axis(QCPAxis::atLeft)->range(); }

/// The figure painted with its origin moved right by `dx` physical pixels (a fraction: layout
/// drift, as another font version's metrics would make it).
QImage translated(const std::function<void(QCustomPlot&)>& figure, double dx) {
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  figure(plot);
  QImage image(style().pngSize, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::white);
  QCPPainter painter(&image);
  painter.scale(2.0, 2.0);
  painter.translate(dx / 2.0, 0.0);
  plot.toPainter(&painter, style().logicalSize.width(), style().logicalSize.height());
  painter.end();
  return image;
}

/// RMS of the figure against itself drawn with `tweak`.
double tweaked(const QImage& reference, const std::function<void(QCustomPlot&)>& figure, const std::function<void(QCustomPlot&)>& tweak) {
  return comparePixels(reference, drawn(figure, tweak)).rms;
}

/// The three figures of the calibration, drawn once per test process.
struct Figures {
  const CaseResult& run = disturbedRun();
  double bound = 0.05 * run.tracking.yd.cwiseAbs().maxCoeff();
  std::function<void(QCustomPlot&)> tracking = [this](QCustomPlot& p) { trackingFigure(p, viewOf(run)); };
  std::function<void(QCustomPlot&)> error = [this](QCustomPlot& p) { errorFigure(p, viewOf(run), bound); };
  std::function<void(QCustomPlot&)> diagnostics = [this](QCustomPlot& p) { diagnosticsFigure(p, viewOf(run)); };
  QImage fig1 = drawn(tracking), fig2 = drawn(error), fig3 = drawn(diagnostics);
};

const Figures& figures() {
  static const Figures f;
  return f;
}

/// A measured RMS, printed (ctest -R Calibration -V shows them: the table of
/// reports/compare/figure_comparison.h) and kept for the other assertions of the test.
double measured(const char* what, const std::function<double()>& measure) {
  static std::map<std::string, double> done;
  const auto found = done.find(what);
  if (found != done.end()) return found->second;
  const double rms = measure();
  std::cout << "calibration: " << what << std::string(std::max<std::size_t>(1, 64 - std::strlen(what)), ' ') << "RMS " << rms
            << "  (default tolerance " << kDefaultTolerance << ")\n";
  return done[what] = rms;
}

std::function<void(QCustomPlot&)> antialiasingOff(QCP::AntialiasedElements e) {
  return [e](QCustomPlot& p) { p.setNotAntialiasedElements(e); };
}
std::function<void(QCustomPlot&)> antialiasingOn(QCP::AntialiasedElements e) {
  return [e](QCustomPlot& p) { p.setAntialiasedElements(e); };
}

/// A laid-out copy of a figure, to read its axes.
std::unique_ptr<QCustomPlot> laidOut(const std::function<void(QCustomPlot&)>& figure) {
  auto plot = std::make_unique<QCustomPlot>();
  plot->resize(style().logicalSize);
  figure(*plot);
  return plot;
}

// The same data drawn differently.
double subPixel(double dx) {
  const std::string what = "Figure 1 moved by " + std::to_string(dx).substr(0, 4) + " pixel";
  return measured(what.c_str(), [dx] { return comparePixels(figures().fig1, translated(figures().tracking, dx)).rms; });
}
double tracking(const char* what, const std::function<void(QCustomPlot&)>& tweak) {
  return measured(what, [&] { return tweaked(figures().fig1, figures().tracking, tweak); });
}

// Real changes.
double curveShift() {
  return measured("Figure 1, the curve y_d moved up by one pixel", [] {
    const Figures& f = figures();
    const auto before = laidOut(f.tracking);
    CaseResult shifted = f.run;
    shifted.tracking.yd.array() += pixelStep(*before, 0);
    const auto after = laidOut([&](QCustomPlot& p) { trackingFigure(p, viewOf(shifted)); });
    pixelStep(*after, 0);
    // The axis range does not move with the curve.
    EXPECT_EQ(yRange(*before, 0).lower, yRange(*after, 0).lower);
    EXPECT_EQ(yRange(*before, 0).upper, yRange(*after, 0).upper);
    return comparePixels(f.fig1, drawn([&](QCustomPlot& p) { trackingFigure(p, viewOf(shifted)); })).rms;
  });
}

double errorCurveShift() {
  // y_d moved by one pixel of the lower panel: C x - y_d moves by one pixel (its range follows
  // the error by a fraction of a pixel), y - y_d above by far less.
  return measured("Figure 2, the curve C x - y_d moved by one pixel", [] {
    const Figures& f = figures();
    CaseResult shifted = f.run;
    shifted.tracking.yd.array() -= pixelStep(*laidOut(f.error), 1);
    return comparePixels(f.fig2, drawn([&](QCustomPlot& p) { errorFigure(p, viewOf(shifted), f.bound); })).rms;
  });
}

/// The diagnostics with K (right panel, linear) or the singular values (left, log) changed.
double diagnosticsChanged(const char* what, const std::function<void(CaseResult&, double bar, double marker)>& change) {
  return measured(what, [&] {
    const Figures& f = figures();
    const auto plot = laidOut(f.diagnostics);
    const double bar = pixelStep(*plot, 1), marker = pixelStep(*plot, 0);
    CaseResult changed = f.run;
    change(changed, bar, marker);
    return comparePixels(f.fig3, drawn([&](QCustomPlot& p) { diagnosticsFigure(p, viewOf(changed)); })).rms;
  });
}

double imageShift() {
  return measured("Figure 1 translated by one whole pixel", [] {
    const QImage& fig1 = figures().fig1;
    QImage moved(fig1.size(), fig1.format());
    moved.fill(Qt::white);
    QPainter painter(&moved);
    painter.drawImage(1, 0, fig1);
    painter.end();
    return comparePixels(fig1, moved).rms;
  });
}

TEST(Calibration, TheDrawnFigureIsTheOneKoopinvWrites) {
  // The calibration draws what savePng writes: the same figure through savePng is pixel-identical,
  // and so is the painter path used for the sub-pixel moves.
  const QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("fig1.png"));
  const auto plot = laidOut(figures().tracking);
  savePng(*plot, path, style().pngSize);
  EXPECT_EQ(comparePixels(FigureFile(path).page(0), figures().fig1).differingPixels, 0);
  EXPECT_EQ(comparePixels(figures().fig1, translated(figures().tracking, 0.0)).differingPixels, 0);
}

// A curve, the bars or the whole figure moved by one whole pixel is a real change: above.
TEST(Calibration, OnePixelMovesAreAboveTheDefaultTolerance) {
  const double bars = diagnosticsChanged("diagnostics, every entry of K one pixel taller",
                                         [](CaseResult& r, double bar, double) { r.fit.K.array() += bar; });
  EXPECT_GT(curveShift(), kDefaultTolerance);
  EXPECT_GT(errorCurveShift(), kDefaultTolerance);
  EXPECT_GT(bars, kDefaultTolerance);
  EXPECT_GT(imageShift(), kDefaultTolerance);
  // With a margin: the default is at most 60% of the smallest of them.
  EXPECT_LT(kDefaultTolerance, 0.6 * std::min({curveShift(), errorCurveShift(), bars}));
}

// Drift by a tenth of a pixel (what other font metrics do to a layout) and the antialiasing of
// small or sparse elements (the window's shading, the zero line, the grid) are rasterisation
// noise: below.
TEST(Calibration, SubPixelDriftIsBelowTheDefaultTolerance) {
  EXPECT_GT(subPixel(0.05), 0.0);
  EXPECT_LT(subPixel(0.05), kDefaultTolerance);
  EXPECT_LT(subPixel(0.1), kDefaultTolerance);
  EXPECT_GT(kDefaultTolerance, 1.15 * subPixel(0.1));
  EXPECT_GT(subPixel(0.25), kDefaultTolerance);  // a quarter pixel is as much as a curve moved by one
  EXPECT_LT(tracking("Figure 1, antialiasing of the window shading off", antialiasingOff(QCP::aeItems)), kDefaultTolerance);
  EXPECT_LT(tracking("Figure 1, antialiasing of the zero line on", antialiasingOn(QCP::aeZeroLine)), kDefaultTolerance);
  EXPECT_LT(tracking("Figure 1, antialiasing of the grid on", antialiasingOn(QCP::aeGrid)), kDefaultTolerance);
}

// Decision: antialiasing switched for the curves or for everything changes the dense figures of
// koopinv more than moving a curve by one pixel does, so no tolerance can pass it and still catch
// that move. It is above the default, on purpose: the pixel check fails, and the data check says
// "data identical" (the rendering alone changed) with the sidecar fields that changed. So is the
// legend's, since it stands below the panels across the figure's width, a row of text and lines.
TEST(Calibration, AntialiasingSwitchedForTheCurvesOrEverythingIsAboveTheDefaultTolerance) {
  const Figures& f = figures();
  EXPECT_GT(tracking("Figure 1, antialiasing of the curves off", antialiasingOff(QCP::aePlottables)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of everything off", antialiasingOff(QCP::aeAll)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of everything on", antialiasingOn(QCP::aeAll)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of the legend on", antialiasingOn(QCP::aeLegend)), kDefaultTolerance);
  EXPECT_GT(measured("Figure 2, antialiasing of everything off", [&] { return tweaked(f.fig2, f.error, antialiasingOff(QCP::aeAll)); }),
            kDefaultTolerance);
  EXPECT_GT(measured("diagnostics, antialiasing of everything off",
                     [&] { return tweaked(f.fig3, f.diagnostics, antialiasingOff(QCP::aeAll)); }),
            kDefaultTolerance);
}

// A single marker or bar moved by a pixel, or one digit of the title, hardly changes the RMS of
// a whole figure: below, and left to the data check of the sidecars (which sees any change of a
// value) and to its notes (the runs).
TEST(Calibration, MovesTooSmallForThePixelsAreBelowTheDefaultTolerance) {
  const double bar = diagnosticsChanged("diagnostics, one entry of K one pixel taller",
                                        [](CaseResult& r, double step, double) { r.fit.K(5) += step; });
  const double marker = diagnosticsChanged("diagnostics, one singular value moved by one pixel",
                                           [](CaseResult& r, double, double factor) { r.fit.singularValues(3) *= factor; });
  const double title = measured("Figure 1, \"run 2\" -> \"run 3\" in the title", [] {
    CaseView other = viewOf(figures().run);
    other.runId = 3;
    return comparePixels(figures().fig1, drawn([&](QCustomPlot& p) { trackingFigure(p, other); })).rms;
  });
  EXPECT_GT(bar, 0.0);
  EXPECT_LT(bar, kDefaultTolerance);
  EXPECT_LT(marker, kDefaultTolerance);
  EXPECT_LT(title, kDefaultTolerance);
}


}  // namespace
}  // namespace koopinv::reports
