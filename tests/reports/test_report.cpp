// SPDX-License-Identifier: GPL-3.0-or-later
// reports::renderReport on a hand-built Report (one run, one short case: a few hundred points),
// the bundled fonts (registerFonts) and the colour map (viridis); the in-place PDF date is
// test_pdf_date.cpp. Real offscreen Qt; the PDFs are checked with poppler (pdfinfo, pdftoppm).
//
// The program has its own main(): it chooses the offscreen platform unless one is set,
// constructs the QApplication and registers the bundled fonts before any test runs. Run as
// `--font-probe` (by RegisterFonts.MakesTheDejaVuFamilyAvailable, with a fontconfig that knows
// no fonts) it registers nothing first and reports what registerFonts changes.

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/input_figure_pixels.h"
#include "tests/core/paper_plant.h"
#include "tests/support/images.h"

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFontInfo>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

#include "common/files.h"
#include "reports/base/figure_export.h"
#include "reports/report.h"
#include "reports/base/style.h"

// GoogleTest prints Qt's strings and dates readably in failure messages (found by ADL).
void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
void PrintTo(const QDateTime& time, std::ostream* os) { *os << time.toString(Qt::ISODateWithMs).toStdString(); }

namespace koopinv::reports {
namespace {

using koopinv::testing::paperPlant;
using koopinv::testing::differingPixels;

// --- a hand-built report ---------------------------------------------------------------------

constexpr int kN = 5;  ///< shifts each way; K has 2 N + r = 12 entries

CaseSpec smallSpec() {
  CaseSpec spec;
  spec.label = "default";
  spec.plant = paperPlant();
  spec.relativeDegree = 2;
  spec.reference = Reference::sine(1.0, 0.3, 0.0);
  spec.op = OperatorSpec{kN, 0.5};
  spec.simulation = SimulationSpec{0.1, Hold::foh, Hold::foh};
  spec.identification.samples = SampleSpec{5.0, 0.5, 20};
  spec.identification.rankThreshold = 1e-8;
  spec.tracking.horizon = 30.0;
  spec.tracking.windowBegin = 10.0;
  spec.tracking.windowEnd = 30.0;
  return spec;
}

/// 301 points on t in [0, 30]: y_d = sin(0.3 t), C x = y_d with a decaying start transient, y =
/// C x with a deterministic ripple standing in for the output noise.
CaseResult smallResult() {
  CaseResult r;
  r.label = "default";
  r.experiments = 2 * kN + 2;
  r.fit.K.resize(2 * kN + 2);
  r.fit.singularValues.resize(2 * kN + 2);
  for (int i = 0; i < 2 * kN + 2; ++i) {
    r.fit.K(i) = 0.1 * std::sin(0.7 * i) - 0.02 * i;
    r.fit.singularValues(i) = 50.0 * std::pow(10.0, -0.8 * i);
  }
  r.fit.rank = 10;
  r.fit.threshold = 1e-8;
  r.fit.residual = 1e-3;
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
    tr.yClean(k) = tr.yd(k) - 0.3 * std::exp(-t) * std::sin(2.0 * t);
    tr.y(k) = tr.yClean(k) + 0.02 * std::sin(7.0 * t);
    tr.u(k) = std::cos(0.3 * t);
  }
  TrackingMetrics m;
  m.maxAbsError = 0.03;
  m.rmsError = 0.014;
  m.cleanMaxAbsError = 1e-3;
  m.cleanRmsError = 5e-4;
  m.sampleMaxAbsError = 0.02;
  tr.metrics = m;
  return r;
}

Report smallReport() {
  ReportRun run;
  run.id = 7;
  run.study = QStringLiteral("unit-study");
  run.description = QStringLiteral("A hand-built run for the report's unit test");
  run.source = QStringLiteral("built-in");
  run.seed = 3;
  run.provenance.command = QStringLiteral("koopinv run unit-study");
  run.replay = QStringLiteral("koopinv run unit-study --seed 3");
  run.provenance.started = QDateTime(QDate(2026, 1, 2), QTime(3, 4, 5), Qt::UTC);
  run.provenance.finished = run.provenance.started.addSecs(2);
  run.provenance.wallSeconds = 2.0;
  run.provenance.computeSeconds = 1.5;
  run.provenance.threads = 2;
  run.provenance.codeVersion = QStringLiteral("v0-test");
  run.provenance.eigenVersion = QStringLiteral("3.4.0");
  run.provenance.qtVersion = QString::fromLatin1(qVersion());
  run.provenance.sqliteVersion = QStringLiteral("3.40.1");
  run.provenance.compiler = QStringLiteral("test compiler");
  run.provenance.host = QStringLiteral("test host");
  run.settings = {{QStringLiteral("seed"), QStringLiteral("3")},
                  {QStringLiteral("operator.N"), QString::number(kN)},
                  {QStringLiteral("operator.dt"), QStringLiteral("0.5")}};
  run.specs = {smallSpec()};
  run.results = {smallResult()};
  Report report;
  report.name = run.study;
  report.databasePath = QStringLiteral("/nowhere/unit.sqlite");
  report.runs = {run};
  return report;
}

// --- helpers ---------------------------------------------------------------------------------

QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

QStringList filesIn(const QString& dir) {
  QStringList paths;
  for (const QString& name : QDir(dir).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot, QDir::Name))
    paths << QDir(dir).filePath(name);
  return paths;
}

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

Outcome runProgram(const QString& program, const QStringList& arguments,
                   const QProcessEnvironment& environment = QProcessEnvironment::systemEnvironment()) {
  QProcess process;
  process.setProcessEnvironment(environment);
  process.start(program, arguments);
  EXPECT_TRUE(process.waitForFinished(60000)) << program.toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
          process.readAllStandardError()};
}

/// pdfinfo's Pages and CreationDate (-isodates), and whether poppler complained.
struct PdfInfo {
  int pages = 0;
  QString creator;
  QDateTime created;
  QByteArray err;
};

PdfInfo pdfInfo(const QString& pdf) {
  const Outcome info = runProgram(QStringLiteral("pdfinfo"), {QStringLiteral("-isodates"), pdf});
  EXPECT_EQ(info.exitCode, 0) << info.err.toStdString();
  PdfInfo result;
  result.err = info.err;
  for (const QString& line : QString::fromUtf8(info.out).split(QLatin1Char('\n'))) {
    const QString value = line.section(QLatin1Char(':'), 1).trimmed();
    if (line.startsWith(QStringLiteral("Pages:"))) result.pages = value.toInt();
    if (line.startsWith(QStringLiteral("Creator:"))) result.creator = value;
    if (line.startsWith(QStringLiteral("CreationDate:"))) result.created = QDateTime::fromString(value, Qt::ISODate).toUTC();
  }
  return result;
}

double inkFraction(const QImage& image) {
  long ink = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      ink += std::min({qRed(p), qGreen(p), qBlue(p)}) < 230;
    }
  return double(ink) / (double(image.width()) * image.height());
}

// --- renderReport ----------------------------------------------------------------------------

TEST(RenderReport, WritesTheFilesItReturnsReportPdfFirst) {
  QTemporaryDir dir;
  const QString out = dir.filePath(QStringLiteral("report"));  // created by renderReport
  const QStringList written = renderReport(smallReport(), out, FigureFormats::all);
  ASSERT_FALSE(written.isEmpty());
  EXPECT_EQ(written.front(), QDir(out).filePath(QStringLiteral("report.pdf")));
  // Exactly the files returned, each once, each non-empty; nothing else in the folder.
  QStringList sorted = written;
  sorted.sort();
  EXPECT_EQ(sorted, filesIn(out));
  EXPECT_EQ(QSet<QString>(written.begin(), written.end()).size(), written.size()) << "a file is listed twice";
  // One case: its tracking, its error, its identification and its input, each as PNG and PDF,
  // each with its sidecar <figure>.json (report.h).
  std::map<QString, std::set<QString>> suffixes;  // by figure
  for (const QString& path : written.mid(1)) {
    const QFileInfo info(path);
    EXPECT_GT(info.size(), 500) << path.toStdString();
    suffixes[info.completeBaseName()].insert(info.suffix());
  }
  ASSERT_EQ(suffixes.size(), 4u);
  std::set<QString> pngs;
  for (const auto& [stem, kinds] : suffixes) {
    EXPECT_EQ(kinds, (std::set<QString>{QStringLiteral("json"), QStringLiteral("pdf"), QStringLiteral("png")})) << stem.toStdString();
    pngs.insert(stem);
  }
  for (const char* kind : {"-tracking", "-error", "-identification", "-input"})
    EXPECT_EQ(std::count_if(pngs.begin(), pngs.end(), [&](const QString& s) { return s.endsWith(QLatin1String(kind)); }), 1) << kind;

  // report.pdf: a real PDF by koopinv, dated by the run's finished time, and it renders.
  const QByteArray pdf = readFile(written.front());
  EXPECT_TRUE(pdf.startsWith("%PDF-1."));
  EXPECT_TRUE(pdf.trimmed().endsWith("%%EOF"));
  const PdfInfo info = pdfInfo(written.front());
  EXPECT_TRUE(info.err.isEmpty()) << info.err.toStdString();
  // Title and plant pages, the four figures two to a page, the reproducibility block.
  EXPECT_GE(info.pages, 4);
  EXPECT_EQ(info.creator, QStringLiteral("koopinv"));
  EXPECT_EQ(info.created.toString(Qt::ISODate), smallReport().runs.front().provenance.finished.toString(Qt::ISODate));
  QTemporaryDir scratch;
  const Outcome raster = runProgram(QStringLiteral("pdftoppm"), {QStringLiteral("-r"), QStringLiteral("30"), QStringLiteral("-png"),
                                                                 written.front(), scratch.filePath(QStringLiteral("page"))});
  EXPECT_EQ(raster.exitCode, 0);
  EXPECT_TRUE(raster.err.isEmpty()) << "poppler: " << raster.err.toStdString();
  EXPECT_EQ(filesIn(scratch.path()).size(), info.pages);

  for (const QString& stem : pngs) {
    const QImage png(QDir(out).filePath(stem + QStringLiteral(".png")));
    EXPECT_EQ(png.size(), style().pngSize) << stem.toStdString();
    EXPECT_GT(inkFraction(png), 0.02) << stem.toStdString();  // measured 4 to 11%: not blank
    const PdfInfo figure = pdfInfo(QDir(out).filePath(stem + QStringLiteral(".pdf")));
    EXPECT_EQ(figure.pages, 1) << stem.toStdString();
    EXPECT_EQ(figure.created.toString(Qt::ISODate), smallReport().runs.front().provenance.finished.toString(Qt::ISODate)) << stem.toStdString();
  }
}

TEST(RenderReport, FormatsChooseTheFiles) {
  QTemporaryDir dir;
  const QStringList all = renderReport(smallReport(), dir.filePath(QStringLiteral("all")), FigureFormats::all);
  const QStringList pdf = renderReport(smallReport(), dir.filePath(QStringLiteral("pdf")), FigureFormats::pdf);
  const QStringList png = renderReport(smallReport(), dir.filePath(QStringLiteral("png")), FigureFormats::png);
  ASSERT_FALSE(pdf.isEmpty());
  ASSERT_FALSE(png.isEmpty());
  EXPECT_EQ(QFileInfo(pdf.front()).fileName(), QStringLiteral("report.pdf"));
  // Besides the asked-for format only the figures' sidecars (<figure>.json, in every format).
  const auto suffix = [](const QString& path) { return QFileInfo(path).suffix(); };
  for (const QString& path : pdf) EXPECT_TRUE(suffix(path) == QStringLiteral("pdf") || suffix(path) == QStringLiteral("json")) << path.toStdString();
  for (const QString& path : png) EXPECT_TRUE(suffix(path) == QStringLiteral("png") || suffix(path) == QStringLiteral("json")) << path.toStdString();
  EXPECT_GE(std::count_if(pdf.begin(), pdf.end(), [&](const QString& p) { return suffix(p) == QStringLiteral("pdf"); }), 4);
  EXPECT_GE(std::count_if(png.begin(), png.end(), [&](const QString& p) { return suffix(p) == QStringLiteral("png"); }), 3);
  std::set<QString> names, expected;
  for (const QString& path : all) names.insert(QFileInfo(path).fileName());
  for (const QString& path : pdf + png) expected.insert(QFileInfo(path).fileName());
  EXPECT_EQ(names, expected);
  EXPECT_EQ(static_cast<std::size_t>(all.size()), names.size()) << "a file is listed twice";
  EXPECT_EQ(filesIn(dir.filePath(QStringLiteral("png"))).size(), png.size());
  // The same figure is the same PNG (and sidecar), whichever format asked for it.
  for (const QString& path : png)
    EXPECT_TRUE(readFile(path) == readFile(dir.filePath(QStringLiteral("all/") + QFileInfo(path).fileName()))) << path.toStdString();
}

TEST(RenderReport, EmptyReportThrowsAndWritesNothing) {
  QTemporaryDir dir;
  Report empty = smallReport();
  empty.runs.clear();
  const QString out = dir.filePath(QStringLiteral("empty"));
  EXPECT_THROW(renderReport(empty, out, FigureFormats::all), std::invalid_argument);
  EXPECT_THROW(renderReport(Report{}, out, FigureFormats::png), std::invalid_argument);
  EXPECT_FALSE(QFileInfo::exists(out));
}

TEST(RenderReport, UnwritableFolderThrowsRuntimeError) {
  QTemporaryDir dir;
  QFile blocker(dir.filePath(QStringLiteral("file")));
  ASSERT_TRUE(blocker.open(QIODevice::WriteOnly));
  blocker.close();
  // A folder below a regular file cannot be made.
  EXPECT_THROW(renderReport(smallReport(), dir.filePath(QStringLiteral("file/report")), FigureFormats::all), std::runtime_error);
}

TEST(RenderReport, TwoRendersWriteTheSameBytes) {
  // PNGs and sidecars are made on a second thread while the next figure is drawn: which thread
  // made a file, and when, must not show in it. Every file, PDFs included, byte for byte.
  QTemporaryDir dir;
  const QStringList a = renderReport(smallReport(), dir.filePath(QStringLiteral("a")), FigureFormats::all);
  const QStringList b = renderReport(smallReport(), dir.filePath(QStringLiteral("b")), FigureFormats::all);
  ASSERT_EQ(a.size(), b.size());
  for (qsizetype i = 0; i < a.size(); ++i) {
    ASSERT_EQ(QFileInfo(a[i]).fileName(), QFileInfo(b[i]).fileName());
    EXPECT_TRUE(readFile(a[i]) == readFile(b[i])) << QFileInfo(a[i]).fileName().toStdString() << " differs between two renderings";
  }
}

TEST(RenderReport, AFigureFileThatCannotBeWrittenThrows) {
  // A folder where the first figure's PNG goes: its writing fails on the file thread, and the
  // failure reaches the caller.
  QTemporaryDir dir;
  const QString out = dir.filePath(QStringLiteral("blocked"));
  const QStringList written = renderReport(smallReport(), out, FigureFormats::png);
  const auto png = std::find_if(written.begin(), written.end(), [](const QString& p) { return p.endsWith(QStringLiteral(".png")); });
  ASSERT_NE(png, written.end());
  ASSERT_TRUE(QFile::remove(*png));
  ASSERT_TRUE(QDir().mkpath(*png));
  EXPECT_THROW(renderReport(smallReport(), out, FigureFormats::png), std::runtime_error);
}

TEST(RenderReport, FiguresFollowTheirDataAndOnlyTheirData) {
  QTemporaryDir dir;
  const Report original = smallReport();
  Report changed = original;
  // y_d and C x a quarter period later: another curve, and the fit (K, singular values) as it was.
  Tracking& tr = changed.runs.front().results.front().tracking;
  for (Eigen::Index k = 0; k < tr.t.size(); ++k) {
    tr.yd(k) = std::cos(0.3 * tr.t(k));
    tr.yClean(k) = tr.yd(k);
  }
  const QStringList a = renderReport(original, dir.filePath(QStringLiteral("a")), FigureFormats::png);
  const QStringList again = renderReport(original, dir.filePath(QStringLiteral("again")), FigureFormats::png);
  const QStringList b = renderReport(changed, dir.filePath(QStringLiteral("b")), FigureFormats::png);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), again.size());
  int trackingFigures = 0;
  for (qsizetype i = 0; i < a.size(); ++i) {
    const QString name = QFileInfo(a[i]).fileName();
    ASSERT_EQ(QFileInfo(b[i]).fileName(), name);
    if (!name.endsWith(QStringLiteral(".png"))) continue;  // the sidecars
    // The same data draws the same bytes.
    EXPECT_TRUE(readFile(a[i]) == readFile(again[i])) << name.toStdString() << " differs between two renderings";
    const long differing = differingPixels(QImage(a[i]), QImage(b[i]));
    if (name.contains(QStringLiteral("-identification"))) {
      EXPECT_EQ(differing, 0) << name.toStdString() << " changed, but K and the singular values did not";
    } else if (name.contains(QStringLiteral("-input"))) {
      // u is the same, and y_d moves from t = 0 in both (no start to mark).
      EXPECT_EQ(differing, 0) << name.toStdString() << " changed, but u did not";
    } else {
      // The curves move over much of the plot (a curve 3 px wide across 1400 px is about 4000
      // pixels; both y_d and C x moved, and the axes' range with them).
      EXPECT_GT(differing, 5000) << name.toStdString() << " does not follow its series";
      ++trackingFigures;
    }
  }
  EXPECT_EQ(trackingFigures, 2);
}

/// The hand-built report with a y_d that rests at 0 until t = 12 s and then moves, and an input
/// that starts before it (the preview): u rises as e^(t - 12) towards t = 12, then swings.
Report previewReport() {
  Report report = smallReport();
  Tracking& tr = report.runs.front().results.front().tracking;
  for (Eigen::Index k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t(k);
    tr.yd(k) = t <= 12.0 ? 0.0 : 0.5 * (1.0 - std::cos(0.4 * (t - 12.0)));
    tr.yClean(k) = tr.yd(k);
    tr.y(k) = tr.yd(k);
    tr.u(k) = t <= 12.0 ? 0.9 * std::exp(t - 12.0) : 0.9 * std::cos(0.6 * (t - 12.0)) - 0.15 * std::sin(1.3 * t);
  }
  return report;
}

/// Checks an input figure drawn from previewReport: the dashed mark at t = 12 s and the curve
/// spanning the rows of min u and max u. `scale` is the image's pixels per logical pixel (2 for
/// the PNG), for the curve's half width.
void expectPreviewInputFigure(const QImage& image, const Tracking& tr, double scale, const std::string& what, bool scaled = false) {
  using namespace koopinv::testing::report_cli;
  const PlotArea area = scaled ? blendedPlotArea(image) : plotArea(image);
  ASSERT_GT(area.width(), 0.5 * image.width()) << what;
  ASSERT_GT(area.height(), 0.4 * image.height()) << what;
  const std::optional<double> mark = markColumn(image, area);
  ASSERT_TRUE(mark.has_value()) << what << ": no dashed line where y_d starts to move";
  EXPECT_NEAR(*mark, timeColumn(area, 0.0, 30.0, 12.0), 1.0 * scale) << what;
  const double lo = tr.u.minCoeff(), hi = tr.u.maxCoeff();
  const CurveExtent extent = inputCurveExtent(image, area);
  ASSERT_GE(extent.top, 0) << what << ": no input curve";
  // The curve is 1.6 logical pixels wide: its top edge half of that above max u's row.
  const double halfWidth = 0.8 * scale;
  EXPECT_NEAR(extent.top, inputRow(area, lo, hi, hi) - halfWidth, 1.0 + scale) << what;
  EXPECT_NEAR(extent.bottom, inputRow(area, lo, hi, lo) + halfWidth, 1.0 + scale) << what;
}

TEST(RenderReport, TheInputFigureDrawsTheStoredInputAndMarksWhereYdStartsToMove) {
  QTemporaryDir dir;
  const Report report = previewReport();
  const Tracking& tr = report.runs.front().results.front().tracking;
  const QString out = dir.filePath(QStringLiteral("report"));
  const QStringList written = renderReport(report, out, FigureFormats::all);
  // The input figure comes last (after the identification), so the other figures keep their numbers.
  const QString stem = QStringLiteral("fig4-input");
  ASSERT_TRUE(written.contains(QDir(out).filePath(stem + QStringLiteral(".png")))) << written.join(QLatin1Char(' ')).toStdString();

  // The PNG, 1600 x 1000: two pixels per logical pixel.
  const QImage png = QImage(QDir(out).filePath(stem + QStringLiteral(".png"))).convertToFormat(QImage::Format_RGB32);
  expectPreviewInputFigure(png, tr, 2.0, "the PNG");

  // The figure's PDF (600 x 375 pt) rasterised by poppler at 192 dpi: 1600 x 1000 again.
  QTemporaryDir scratch;
  const QString prefix = scratch.filePath(QStringLiteral("figure"));
  Outcome raster = runProgram(QStringLiteral("pdftoppm"), {QStringLiteral("-r"), QStringLiteral("192"), QStringLiteral("-png"),
                                                           QDir(out).filePath(stem + QStringLiteral(".pdf")), prefix});
  ASSERT_EQ(raster.exitCode, 0) << raster.err.toStdString();
  EXPECT_TRUE(raster.err.isEmpty()) << raster.err.toStdString();
  ASSERT_EQ(filesIn(scratch.path()).size(), 1);
  const QImage figurePdf = QImage(filesIn(scratch.path()).front()).convertToFormat(QImage::Format_RGB32);
  EXPECT_EQ(figurePdf.size(), QSize(1600, 1000));
  expectPreviewInputFigure(figurePdf, tr, 2.0, "the figure's PDF");
  QFile::remove(filesIn(scratch.path()).front());

  // report.pdf: the page whose caption names fig4-input, rasterised at 300 dpi; figure 4 is the
  // lower one of its page (two to a page), in the box report_pdf.cpp gives it: x from the margin
  // (56 of 793.7 page pixels at 96 dpi) over the text width, y below the upper figure's box and
  // caption (56 + 426.06 + 70), 426.06 high.
  const QString pdf = QDir(out).filePath(QStringLiteral("report.pdf"));
  const Outcome text = runProgram(QStringLiteral("pdftotext"), {QStringLiteral("-layout"), pdf, QStringLiteral("-")});
  ASSERT_EQ(text.exitCode, 0) << text.err.toStdString();
  // Qt shapes "fi" into its ligature glyph, which pdftotext gives back as U+FB01.
  const QStringList pages = QString::fromUtf8(text.out).replace(QChar(0xFB01), QStringLiteral("fi")).split(QLatin1Char('\f'));
  int page = -1;
  for (int p = 0; p < pages.size(); ++p)
    if (pages[p].contains(stem + QStringLiteral(" (figure 4)"))) page = p + 1;
  ASSERT_GT(page, 0) << "no page captions " << stem.toStdString();
  const QString caption = QJsonDocument::fromJson(readFile(QDir(out).filePath(stem + QStringLiteral(".json"))))[QStringLiteral("caption")].toString();
  EXPECT_TRUE(caption.contains(QStringLiteral("the dashed line marks t = 12 s, where y_d starts to move"))) << caption.toStdString();
  raster = runProgram(QStringLiteral("pdftoppm"), {QStringLiteral("-r"), QStringLiteral("300"), QStringLiteral("-png"), QStringLiteral("-f"),
                                                   QString::number(page), QStringLiteral("-l"), QString::number(page), pdf, prefix});
  ASSERT_EQ(raster.exitCode, 0) << raster.err.toStdString();
  ASSERT_EQ(filesIn(scratch.path()).size(), 1);
  const QImage pageImage = QImage(filesIn(scratch.path()).front()).convertToFormat(QImage::Format_RGB32);
  const double perPixel = pageImage.width() / 793.7;
  const double figureHeight = 500.0 * (793.7 - 2 * 56.0) / 800.0;
  const QRect box(static_cast<int>(56.0 * perPixel), static_cast<int>((56.0 + figureHeight + 70.0) * perPixel),
                  static_cast<int>((793.7 - 2 * 56.0) * perPixel), static_cast<int>(figureHeight * perPixel));
  expectPreviewInputFigure(pageImage.copy(box), tr, perPixel * 681.7 / 800.0, "report.pdf's page", true);

  // A y_d that moves from t = 0 (smallReport's sine) has no mark.
  const QString plain = dir.filePath(QStringLiteral("plain"));
  renderReport(smallReport(), plain, FigureFormats::png);
  const QImage sine = QImage(QDir(plain).filePath(stem + QStringLiteral(".png"))).convertToFormat(QImage::Format_RGB32);
  EXPECT_FALSE(koopinv::testing::report_cli::markColumn(sine, koopinv::testing::report_cli::plotArea(sine)).has_value());
}

// --- fonts and colours -----------------------------------------------------------------------

TEST(RegisterFonts, MakesTheDejaVuFamilyAvailable) {
  // In this process (main registered them): the families are there, and the style's font
  // resolves to them; registering again is harmless.
  EXPECT_NO_THROW(registerFonts());
  const QStringList families = QFontDatabase::families();
  EXPECT_TRUE(families.contains(style().family));
  EXPECT_TRUE(families.contains(style().monoFamily));
  EXPECT_EQ(QFontInfo(styleFont(10.0)).family(), style().family);
  EXPECT_EQ(QFontInfo(styleFont(10.0, true)).family(), style().family);
  EXPECT_TRUE(QFontInfo(styleFont(10.0, true)).bold());

  // On a machine without the fonts, registerFonts is what makes them available: a child
  // process whose fontconfig knows no fonts at all reports the families before and after.
  QTemporaryDir dir;
  const QString config = dir.filePath(QStringLiteral("fonts.conf"));
  QFile file(config);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.write("<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig>\n"
             "  <cachedir>" + dir.filePath(QStringLiteral("cache")).toUtf8() + "</cachedir>\n</fontconfig>\n");
  file.close();
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.insert(QStringLiteral("FONTCONFIG_FILE"), config);
  environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
  environment.insert(QStringLiteral("QT_QPA_FONTDIR"), dir.filePath(QStringLiteral("no-fonts")));
  const Outcome probe = runProgram(QCoreApplication::applicationFilePath(), {QStringLiteral("--font-probe")}, environment);
  ASSERT_EQ(probe.exitCode, 0) << probe.err.toStdString();
  std::map<QString, QString> lines;
  for (const QString& line : QString::fromUtf8(probe.out).split(QLatin1Char('\n'), Qt::SkipEmptyParts))
    lines[line.section(QLatin1Char('='), 0, 0)] = line.section(QLatin1Char('='), 1);
  EXPECT_EQ(lines[QStringLiteral("before")], QStringLiteral("0")) << "the child sees DejaVu before registering: " << probe.out.toStdString();
  EXPECT_EQ(lines[QStringLiteral("after")], QStringLiteral("1")) << probe.out.toStdString() << probe.err.toStdString();
  EXPECT_EQ(lines[QStringLiteral("resolved")], style().family) << probe.out.toStdString();
}

/// --font-probe: the child's side of RegisterFonts.MakesTheDejaVuFamilyAvailable.
int fontProbe() {
  const auto present = [] {
    const QStringList families = QFontDatabase::families();
    return families.contains(style().family) && families.contains(style().monoFamily);
  };
  std::cout << "before=" << present() << std::endl;
  try {
    registerFonts();
  } catch (const std::exception& error) {
    std::cout << "error=" << error.what() << std::endl;
    return 0;
  }
  std::cout << "after=" << present() << std::endl;
  std::cout << "resolved=" << QFontInfo(styleFont(10.0)).family().toStdString() << std::endl;
  return 0;
}

TEST(Viridis, EndsAndMiddleAreTheMapsColours) {
  // matplotlib's viridis: 0 -> (0.267004, 0.004874, 0.329415), 0.5 -> (0.127568, 0.566949,
  // 0.550556), 1 -> (0.993248, 0.906157, 0.143936). QColor keeps 16 bits a channel; 1e-4
  // allows for the float the value passes through.
  const auto expectColour = [](const QColor& c, double r, double g, double b, const char* what) {
    EXPECT_NEAR(c.redF(), r, 1e-4) << what;
    EXPECT_NEAR(c.greenF(), g, 1e-4) << what;
    EXPECT_NEAR(c.blueF(), b, 1e-4) << what;
  };
  expectColour(viridis(0.0), 0.267004, 0.004874, 0.329415, "viridis(0)");
  expectColour(viridis(0.5), 0.127568, 0.566949, 0.550556, "viridis(0.5)");
  expectColour(viridis(1.0), 0.993248, 0.906157, 0.143936, "viridis(1)");
  // As 8-bit colours: the well-known #440154 and #fde725.
  EXPECT_EQ(viridis(0.0).name(), QStringLiteral("#440154"));
  EXPECT_EQ(viridis(1.0).name(), QStringLiteral("#fde725"));
  // Clamped outside [0, 1].
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  // Lightness grows along the map (perceptually uniform, dark to light).
  double previous = -1.0;
  for (int i = 0; i <= 20; ++i) {
    const QColor c = viridis(i / 20.0);
    const double luma = 0.2126 * c.redF() + 0.7152 * c.greenF() + 0.0722 * c.blueF();
    EXPECT_GT(luma, previous) << "at " << i / 20.0;
    previous = luma;
  }
}

}  // namespace
}  // namespace koopinv::reports

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  // As koopinv's main does (reports/base/figure_export.h): Qt's PDFs are written in UTC, and Qt's
  // runtime folder is a private one of this process (silencing XDG_RUNTIME_DIR warnings).
  qputenv("TZ", "UTC");
  tzset();
  static QTemporaryDir runtime;
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) qputenv("XDG_RUNTIME_DIR", runtime.path().toLocal8Bit());
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "--font-probe") return koopinv::reports::fontProbe();
  koopinv::reports::registerFonts();
  return RUN_ALL_TESTS();
}
