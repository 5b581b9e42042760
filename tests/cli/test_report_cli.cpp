// SPDX-License-Identifier: GPL-3.0-or-later
// Reports end to end, their contents: the paper report's files, report.pdf (A4, by koopinv, the
// bundled DejaVu fonts embedded, every page rendered) and the figures as PDF and PNG, checked
// through poppler (pdfinfo, pdffonts, pdftoppm, pdftotext) and by their pixels; and the report of
// the Theorem 1 sweep with its surface (report_cli.h).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>

#include "tests/cli/report_cli.h"
#include "tests/cli/tracking_figure_pixels.h"
#include "tests/support/images.h"
#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

namespace koopinv::testing::report_cli {
namespace {

TEST_F(PaperReport, RunPrintsTheReportPathAndWritesReportAndEveryFigureAsPngAndPdf) {
  // The path on stderr (stdout stays the run summary), relative to the working directory as
  // given with --out, naming D/paper-<first id>/report.pdf.
  const QString expected = QDir(s().report).filePath(QStringLiteral("report.pdf"));
  const QRegularExpression line(QStringLiteral("koopinv: report: (\\S+)\n"));
  const QRegularExpressionMatch match = line.match(QString::fromUtf8(s().run.err));
  ASSERT_TRUE(match.hasMatch()) << "stderr: " << s().run.err.toStdString();
  EXPECT_EQ(QFileInfo(QDir(s().dir.path()).filePath(match.captured(1))).canonicalFilePath(), QFileInfo(expected).canonicalFilePath());
  EXPECT_FALSE(s().run.out.contains("koopinv: report:"));
  EXPECT_TRUE(QFileInfo(expected).isFile());
  EXPECT_EQ(entriesIn(s().out), QStringList{QStringLiteral("paper-%1").arg(s().ids.front())});

  const QStringList files = filesIn(s().report);
  const std::vector<FigureName> pngs = figureStems(files, QStringLiteral(".png"));
  const std::vector<FigureName> pdfs = figureStems(files, QStringLiteral(".pdf"));
  const std::vector<FigureName> sidecars = figureStems(files, QStringLiteral(".json"));
  ASSERT_GE(pngs.size(), 8u);
  // Every figure both ways with its sidecar <figure>.json (reports/report.h), numbered 1..F
  // without gaps, and nothing else in the folder.
  ASSERT_EQ(pngs.size(), pdfs.size());
  ASSERT_EQ(pngs.size(), sidecars.size());
  QStringList expectedFiles{QStringLiteral("report.pdf")};
  for (std::size_t i = 0; i < pngs.size(); ++i) {
    EXPECT_EQ(pngs[i].number, static_cast<int>(i + 1));
    EXPECT_EQ(pngs[i].stem, pdfs[i].stem);
    EXPECT_EQ(pngs[i].stem, sidecars[i].stem);
    expectedFiles << pngs[i].stem + QStringLiteral(".png") << pngs[i].stem + QStringLiteral(".pdf") << pngs[i].stem + QStringLiteral(".json");
    EXPECT_GT(QFileInfo(reportFile(pngs[i].stem + QStringLiteral(".png"))).size(), 10000) << pngs[i].stem.toStdString();
  }
  expectedFiles.sort();
  EXPECT_EQ(files, expectedFiles);
  // The paper's Figures 1-3 first (docs/reports.md), and the identification of every case.
  EXPECT_EQ(pngs[0].stem, QStringLiteral("fig1-tracking"));
  EXPECT_EQ(pngs[1].stem, QStringLiteral("fig2-error"));
  EXPECT_EQ(pngs[2].stem, QStringLiteral("fig3-monte-carlo"));
  const long identification = std::count_if(pngs.begin(), pngs.end(), [](const FigureName& f) { return f.stem.endsWith(QStringLiteral("-identification")); });
  EXPECT_EQ(identification, 5) << "one per case: paper-nominal 1, paper-disturbed 1, paper-monte-carlo 3";
}

TEST_F(PaperReport, ReportPdfIsA4ByKoopinvWithEmbeddedDejaVuAndEveryPageRenders) {
  const QString pdf = reportFile(QStringLiteral("report.pdf"));
  std::map<QString, QString> info = pdfInfo(pdf);
  EXPECT_EQ(info[QStringLiteral("Creator")], QStringLiteral("koopinv"));
  EXPECT_TRUE(info[QStringLiteral("Producer")].startsWith(QStringLiteral("Qt "))) << info[QStringLiteral("Producer")].toStdString();
  const int pages = info[QStringLiteral("Pages")].toInt();
  ASSERT_GE(pages, 8);

  // A4 is 210 x 297 mm = 595.28 x 841.89 pt; Qt writes the MediaBox in whole points
  // (595 x 842), hence 0.5 pt.
  const std::vector<QSizeF> sizes = pageSizes(pdf, pages);
  ASSERT_EQ(static_cast<int>(sizes.size()), pages);
  for (int p = 0; p < pages; ++p) {
    EXPECT_NEAR(sizes[p].width(), 210.0 / 25.4 * 72.0, 0.5) << "page " << p + 1;
    EXPECT_NEAR(sizes[p].height(), 297.0 / 25.4 * 72.0, 0.5) << "page " << p + 1;
  }
  EXPECT_TRUE(info[QStringLiteral("Page size")].startsWith(QStringLiteral("595.276 x 841.89 pts (A4)")) ||
              info[QStringLiteral("Page size")].startsWith(QStringLiteral("595 x 842 pts (A4)")))
      << info[QStringLiteral("Page size")].toStdString();

  // The number of pages is what the report holds: the footer numbers every page "p of N"
  // with N the page count, and the figures sit two to a page, each once, in order, named
  // by its file's stem in its caption.
  const QStringList texts = pageTexts(pdf);
  ASSERT_EQ(texts.size(), pages);
  for (int p = 0; p < pages; ++p)
    EXPECT_TRUE(texts[p].contains(QStringLiteral("page %1 of %2").arg(p + 1).arg(pages))) << "page " << p + 1 << ":\n"
                                                                                          << texts[p].right(300).toStdString();
  EXPECT_TRUE(texts[0].contains(QStringLiteral("koopinv report: paper"))) << texts[0].left(300).toStdString();
  const std::vector<FigureName> figures = figureStems(filesIn(s().report), QStringLiteral(".png"));
  std::vector<int> pageOf;
  for (const FigureName& figure : figures) {
    std::vector<int> on;
    const QRegularExpression caption(QStringLiteral("\\b%1\\b").arg(QRegularExpression::escape(figure.stem)));
    for (int p = 0; p < pages; ++p)
      if (texts[p].contains(caption)) on.push_back(p);
    ASSERT_EQ(on.size(), 1u) << figure.stem.toStdString() << " is on " << on.size() << " pages";
    pageOf.push_back(on.front());
  }
  std::set<int> figurePages(pageOf.begin(), pageOf.end());
  EXPECT_EQ(figurePages.size(), (figures.size() + 1) / 2);
  for (std::size_t i = 0; i < pageOf.size(); ++i) EXPECT_EQ(pageOf[i], pageOf[0] + static_cast<int>(i / 2)) << figures[i].stem.toStdString();

  // Fonts: only the bundled DejaVu family, every one embedded.
  const Outcome fonts = runProgram(QStringLiteral("pdffonts"), {pdf}, s().dir.path());
  ASSERT_EQ(fonts.exitCode, 0) << fonts.err.toStdString();
  EXPECT_TRUE(fonts.err.isEmpty()) << fonts.err.toStdString();
  const QStringList lines = QString::fromUtf8(fonts.out).split(QLatin1Char('\n'), Qt::SkipEmptyParts).mid(2);
  ASSERT_FALSE(lines.isEmpty()) << "no fonts in report.pdf: " << fonts.out.toStdString();
  std::set<QString> names;
  for (const QString& row : lines) {
    const QStringList columns = row.split(QLatin1Char(' '), Qt::SkipEmptyParts);
    ASSERT_GE(columns.size(), 7) << row.toStdString();
    // name, type..., encoding, emb, sub, uni, object, ID: emb is the fifth column from the end.
    const QString name = columns.front().section(QLatin1Char('+'), -1);  // subset prefix ABCDEF+
    names.insert(name);
    EXPECT_TRUE(name.startsWith(QStringLiteral("DejaVuSans"))) << "a font outside the bundled family: " << row.toStdString();
    EXPECT_EQ(columns[columns.size() - 5], QStringLiteral("yes")) << "not embedded: " << row.toStdString();
  }
  EXPECT_TRUE(names.count(QStringLiteral("DejaVuSans"))) << fonts.out.toStdString();
  EXPECT_TRUE(names.count(QStringLiteral("DejaVuSans-Bold"))) << fonts.out.toStdString();  // titles and headings

  // Every page renders without a word from poppler, and none is blank. At 50 dpi an A4 page is
  // 414 x 585 pixels; the footer alone inks about 0.2% of it, the emptiest page of the paper
  // report (its closing page) about 4.6%: 1% tells them apart. The title page carries its title
  // in its top tenth (about 8% ink there).
  const std::vector<QImage> images = rasterise(pdf, 50, s().dir.path());
  ASSERT_EQ(static_cast<int>(images.size()), pages);
  for (int p = 0; p < pages; ++p) {
    EXPECT_NEAR(images[p].width(), 414, 1);
    EXPECT_NEAR(images[p].height(), 585, 1);
    const double ink = inkFraction(images[p]);
    EXPECT_GT(ink, 0.01) << "page " << p + 1 << " is blank (ink " << ink << ")";
  }
  EXPECT_GT(inkFraction(images[0], QRect(0, 0, images[0].width(), images[0].height() / 10)), 0.01) << "the title page has no title";
  // Figure pages carry plots: 7 to 11% ink with two figures, 3% with one (the last page of an
  // odd number of figures), much more than their captions alone (about 1%).
  for (const int p : figurePages)
    EXPECT_GT(inkFraction(images[p]), p == *figurePages.rbegin() && figures.size() % 2 == 1 ? 0.02 : 0.04) << "figure page " << p + 1;
}

TEST_F(PaperReport, EveryFigureIsAOnePagePdfAndAFullSizePng) {
  const std::vector<FigureName> figures = figureStems(filesIn(s().report), QStringLiteral(".pdf"));
  ASSERT_FALSE(figures.empty());
  QTemporaryDir scratch;
  for (const FigureName& figure : figures) {
    SCOPED_TRACE(figure.stem.toStdString());
    const QString pdf = reportFile(figure.stem + QStringLiteral(".pdf"));
    std::map<QString, QString> info = pdfInfo(pdf);
    EXPECT_EQ(info[QStringLiteral("Pages")], QStringLiteral("1"));
    EXPECT_EQ(info[QStringLiteral("Creator")], QStringLiteral("koopinv"));
    // The logical figure, 800 x 500 pixels at 96 dpi: 600 x 375 pt.
    EXPECT_TRUE(info[QStringLiteral("Page size")].startsWith(QStringLiteral("600 x 375 pts"))) << info[QStringLiteral("Page size")].toStdString();
    const std::vector<QImage> pages = rasterise(pdf, 50, scratch.path());
    ASSERT_EQ(pages.size(), 1u);
    // Measured 7 to 20% ink; a page without the plot would be white.
    EXPECT_GT(inkFraction(pages[0]), 0.03) << "the figure's PDF renders blank";

    // The PNG: style().pngSize, 1600 x 1000, with a plot on it (axes, lines, text: measured 4.3
    // to 16% ink and 750 to 4900 colours; a blank or single-colour image has neither).
    const QImage png = loadPng(reportFile(figure.stem + QStringLiteral(".png")));
    EXPECT_EQ(png.size(), QSize(1600, 1000));
    EXPECT_GT(inkFraction(png), 0.03);
    EXPECT_GT(distinctColours(png), 100u);
    // The PDF and the PNG show the same picture: their ink agrees to a factor of 2.5 (measured
    // 1.3 to 1.7: at 50 dpi anti-aliasing spreads lines and text over more of the page than at
    // the PNG's 192 dpi).
    const double inkPdf = inkFraction(pages[0]), inkPng = inkFraction(png);
    EXPECT_LT(std::max(inkPdf, inkPng) / std::min(inkPdf, inkPng), 2.5) << inkPdf << " vs " << inkPng;
  }
}

TEST_F(PaperReport, TrackingFigureDrawsTheDesiredOutputWhereTheDataSays) {
  // The premise, from the stored data: fig1-tracking is paper-disturbed's, whose y_d is
  // sin(0.1 t) on t in [0, 100].
  const std::int64_t disturbed = idOf(QStringLiteral("paper-disturbed"));
  const auto exported = exportedSeries(s().dir.path(), s().db, disturbed);
  ASSERT_EQ(exported.size(), 1u);
  const std::vector<double>& t = exported.begin()->second.at(QStringLiteral("t"));
  const std::vector<double>& yd = exported.begin()->second.at(QStringLiteral("y_d"));
  ASSERT_GT(t.size(), 1000u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 100.0, 1e-9);
  for (std::size_t k = 0; k < t.size(); k += 97) ASSERT_NEAR(yd[k], std::sin(0.1 * t[k]), 1e-12) << "t = " << t[k];

  const QImage image = loadPng(reportFile(QStringLiteral("fig1-tracking.png")));
  ASSERT_EQ(image.size(), QSize(1600, 1000));
  // The peak at 5 pi and the trough at 15 pi fix the vertical scale; then the zero crossings
  // at 10 pi and 20 pi, the next peak at 25 pi and three points on the slopes must lie on the
  // rows the data predicts. Tolerance 3 px: the dashed line is 3.2 px wide and found to a
  // fraction of a pixel, and the axis lines place the columns to about a pixel, which on the
  // steepest slope (about 1.7 rows per column) moves the row by under 2 px.
  const auto sine = [](double time) { return std::sin(0.1 * time); };
  expectCurveFollows(image, 0.0, 100.0, sine, {5 * kPi, 15 * kPi}, {10 * kPi, 20 * kPi, 25 * kPi, 20.0, 40.0, 90.0}, 3.0);
}

// =============================================================================================
// The Theorem 1 sweep.

TEST(SweepReport, StoresEveryCaseDrawsTheSweepAndTheSurfaceAndMeetsTheorem1) {
  QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-sweep"), QStringLiteral("--db"), db,
                                           QStringLiteral("--out"), QStringLiteral("D"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject runJson = jsonObject(run.out);
  const std::vector<std::int64_t> ids = runIds(runJson);
  ASSERT_EQ(ids.size(), 1u);
  const std::int64_t id = ids.front();

  // 20 values of N times 13 of dt, all stored.
  const Outcome shown = koopinvIn(dir.path(), {QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--json"),
                                             QStringLiteral("--db"), db});
  ASSERT_EQ(shown.exitCode, 0) << shown.err.toStdString();
  const QJsonArray cases = jsonObject(shown.out)[QStringLiteral("run")][QStringLiteral("cases")].toArray();
  ASSERT_EQ(cases.size(), 260);
  std::map<QString, double> error;
  for (const QJsonValue& c : cases)
    error[c[QStringLiteral("label")].toString()] = c[QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble(-1.0);
  EXPECT_EQ(error.size(), 260u) << "labels are unique";
  // The stored numbers are the computed ones (run --json), bit for bit.
  const QJsonArray computed = runJson[QStringLiteral("runs")][0][QStringLiteral("cases")].toArray();
  ASSERT_EQ(computed.size(), 260);
  for (const QJsonValue& c : computed)
    EXPECT_EQ(error[c[QStringLiteral("label")].toString()], c[QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble(-2.0))
        << c[QStringLiteral("label")].toString().toStdString();

  // Theorem 1: the error falls like e^(-N dt) for the zero at +1; doubling N at dt = 0.5 (N dt
  // from 5 to 10) divides it by about e^5 = 148 (144 measured). At least a factor 10 leaves
  // room for the floor and the transient while still failing if the preview does nothing.
  const double n10 = error[QStringLiteral("N=10 dt=0.5")], n20 = error[QStringLiteral("N=20 dt=0.5")];
  ASSERT_GT(n10, 0.0);
  ASSERT_GT(n20, 0.0);
  EXPECT_GE(n10 / n20, 10.0) << "N=10: " << n10 << ", N=20: " << n20;

  // Series only for the cases in store_series.
  const QJsonObject study = jsonObject(koopinvIn(dir.path(), {QStringLiteral("studies"), QStringLiteral("show"), QStringLiteral("paper-sweep")}).out);
  std::set<QString> kept;
  for (const QJsonValue& label : study[QStringLiteral("store_series")].toArray()) kept.insert(label.toString());
  ASSERT_FALSE(kept.empty());
  const auto exported = exportedSeries(dir.path(), db, id);
  std::set<QString> labels;
  for (const auto& [label, series] : exported) {
    labels.insert(label);
    EXPECT_GT(series.at(QStringLiteral("t")).size(), 1000u) << label.toStdString();
  }
  EXPECT_EQ(labels, kept);

  // The report: the sweep figure and the OSMesa surface, both drawn.
  const QString folder = dir.filePath(QStringLiteral("D/paper-sweep-%1").arg(id));
  EXPECT_TRUE(run.err.contains(QStringLiteral("koopinv: report: D/paper-sweep-%1/report.pdf").arg(id).toUtf8())) << run.err.toStdString();
  const QImage sweep = loadPng(QDir(folder).filePath(QStringLiteral("fig1-sweep.png")));
  const QImage surface = loadPng(QDir(folder).filePath(QStringLiteral("fig2-surface.png")));
  EXPECT_EQ(sweep.size(), QSize(1600, 1000));
  EXPECT_EQ(surface.size(), QSize(1600, 1000));
  // The colour map has a cell per (N, dt), 260 cells in many colours; the lit surface shades
  // viridis continuously: thousands of colours. A blank image has one colour, a failed GL
  // context (OSMesa behind Qt's libOpenGL) gives background and labels only.
  EXPECT_GT(inkFraction(sweep), 0.1);
  EXPECT_GT(distinctColours(sweep), 200u);
  EXPECT_GT(inkFraction(surface), 0.1);
  EXPECT_GT(distinctColours(surface), 2000u);
  QTemporaryDir scratch;
  for (const char* name : {"fig1-sweep.pdf", "fig2-surface.pdf"}) {
    const QString pdf = QDir(folder).filePath(QString::fromLatin1(name));
    EXPECT_EQ(pdfInfo(pdf)[QStringLiteral("Pages")], QStringLiteral("1")) << name;
    const std::vector<QImage> pages = rasterise(pdf, 50, scratch.path());
    ASSERT_EQ(pages.size(), 1u) << name;
    EXPECT_GT(inkFraction(pages[0]), 0.1) << name;
  }
}

}  // namespace
}  // namespace koopinv::testing::report_cli
