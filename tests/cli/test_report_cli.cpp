// SPDX-License-Identifier: GPL-3.0-or-later
// Reports end to end: the real koopinv binary renders reports from a real run database in a
// temporary directory, and the files are checked as a reader would see them: report.pdf and
// the figure PDFs through poppler (pdfinfo, pdffonts, pdftoppm, pdftotext), the PNGs by their
// pixels. The database is changed behind koopinv's back with SQLite's own C API to prove that a
// report draws what is stored and recomputes nothing.
//
// The paper study runs once per test process (PaperReport::SetUpTestSuite); ctest runs each
// test in a process of its own, so the tests that need it are few and check much each.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/images.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtEndian>

#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/raw_sqlite_file.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

// GoogleTest prints Qt's strings and dates readably in failure messages (found by ADL).
void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
void PrintTo(const QDateTime& time, std::ostream* os) { *os << time.toString(Qt::ISODateWithMs).toStdString(); }

namespace {

using koopinv::testing::differingPixels;
using koopinv::testing::distinctColours;
using koopinv::testing::figureStems;
using koopinv::testing::FigureName;
using koopinv::testing::filesIn;
using koopinv::testing::inkFraction;
using koopinv::testing::jsonObject;
using koopinv::testing::koopinvIn;
using koopinv::testing::loadPng;
using koopinv::testing::Outcome;
using koopinv::testing::pageSizes;
using koopinv::testing::pageTexts;
using koopinv::testing::pdfInfo;
using koopinv::testing::rasterise;
using koopinv::testing::runIds;
using koopinv::testing::runProgram;
using koopinv::testing::sidecarValues;

constexpr double kPi = std::numbers::pi;

QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

/// Everything in `dir`, files and folders.
QStringList entriesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden, QDir::Name);
}

QStringList idArguments(const std::vector<std::int64_t>& ids) {
  QStringList words;
  for (const std::int64_t id : ids) words << QString::number(id);
  return words;
}

// --- pixels ----------------------------------------------------------------------------------

/// The colour of the axis lines, ticks and labels (reports/style.h: axis = 60, 60, 60).
bool isAxisGrey(QRgb p) { return std::abs(qRed(p) - 60) <= 12 && std::abs(qGreen(p) - 60) <= 12 && std::abs(qBlue(p) - 60) <= 12; }
/// The desired output y_d is drawn black (dashed); everything else dark is the axis grey
/// (60, 60, 60) or lighter, so "darker than 45 in every channel" is y_d.
bool isDesiredBlack(QRgb p) { return qRed(p) < 45 && qGreen(p) < 45 && qBlue(p) < 45; }
/// The measured output y: light blue (86, 180, 233), also where anti-aliased into white or the
/// grey window shading.
bool isMeasuredBlue(QRgb p) { return qBlue(p) - qRed(p) > 50 && qGreen(p) - qRed(p) > 30; }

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

PlotArea plotArea(const QImage& image) {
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
CurvePoint curveRow(const QImage& image, const PlotArea& area, double x, std::optional<double> near = std::nullopt) {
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
void expectCurveFollows(const QImage& image, double t0, double t1, const std::function<double(double)>& yd,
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

// --- the stored data -----------------------------------------------------------------------

/// The series of a run as `koopinv runs export ID` gives them (CSV: case,t,y_d,u,y,y_clean).
std::map<QString, std::map<QString, std::vector<double>>> exportedSeries(const QString& dir, const QString& db, std::int64_t id) {
  const Outcome exported = koopinvIn(dir, {QStringLiteral("runs"), QStringLiteral("export"), QString::number(id), QStringLiteral("--db"), db});
  EXPECT_EQ(exported.exitCode, 0) << exported.err.toStdString();
  std::map<QString, std::map<QString, std::vector<double>>> cases;
  const QList<QByteArray> lines = exported.out.split('\n');
  if (lines.isEmpty()) return cases;
  const QList<QByteArray> header = lines[0].trimmed().split(',');
  EXPECT_EQ(header.value(0), QByteArray("case")) << lines[0].toStdString();
  for (qsizetype i = 1; i < lines.size(); ++i) {
    const QList<QByteArray> cells = lines[i].trimmed().split(',');
    if (cells.size() != header.size()) continue;
    auto& series = cases[QString::fromUtf8(cells[0])];
    for (qsizetype c = 1; c < cells.size(); ++c) series[QString::fromUtf8(header[c])].push_back(cells[c].toDouble());
  }
  return cases;
}

/// finished_at of a stored run, from `koopinv runs show ID --json`, truncated to the second (a
/// PDF date has whole seconds).
QDateTime finishedAtTime(const QString& dir, const QString& db, std::int64_t id) {
  const Outcome shown = koopinvIn(dir, {QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--json"),
                                      QStringLiteral("--db"), db});
  EXPECT_EQ(shown.exitCode, 0) << shown.err.toStdString();
  const QString text = jsonObject(shown.out)[QStringLiteral("run")][QStringLiteral("finished_at")].toString();
  QDateTime finished = QDateTime::fromString(text, Qt::ISODateWithMs);
  EXPECT_TRUE(finished.isValid()) << text.toStdString();
  finished = finished.toUTC();
  return finished.addMSecs(-finished.time().msec());
}

QString finishedAt(const QString& dir, const QString& db, std::int64_t id) {
  return finishedAtTime(dir, db, id).toString(Qt::ISODate);
}

/// pdfinfo's CreationDate of `pdf` as an ISO 8601 UTC string (2026-12-12T12:53:32Z).
QString pdfCreationDate(const QString& pdf) {
  const QString text = pdfInfo(pdf)[QStringLiteral("CreationDate")];
  const QDateTime date = QDateTime::fromString(text, Qt::ISODate);
  EXPECT_TRUE(date.isValid()) << pdf.toStdString() << ": CreationDate '" << text.toStdString() << "'";
  return date.toUTC().toString(Qt::ISODate);
}

// =============================================================================================
// The paper report: `koopinv run paper --db F --out D`, once per test process.

class PaperReport : public ::testing::Test {
 protected:
  struct Shared {
    QTemporaryDir dir;
    Outcome run;
    std::vector<std::int64_t> ids;  ///< as `runs list --json` gives them, oldest first
    std::map<std::int64_t, QString> study;
    QString db, out, report;  ///< report: the report folder D/paper-<first id>
  };
  static std::unique_ptr<Shared> shared_;

  static void SetUpTestSuite() {
    shared_ = std::make_unique<Shared>();
    Shared& s = *shared_;
    ASSERT_TRUE(s.dir.isValid());
    s.db = s.dir.filePath(QStringLiteral("F.sqlite"));
    s.out = s.dir.filePath(QStringLiteral("D"));
    s.run = koopinvIn(s.dir.path(), {QStringLiteral("run"), QStringLiteral("paper"), QStringLiteral("--db"), s.db, QStringLiteral("--out"), s.out});
    const Outcome list = koopinvIn(s.dir.path(), {QStringLiteral("runs"), QStringLiteral("list"), QStringLiteral("--json"), QStringLiteral("--db"), s.db});
    for (const QJsonValue& run : jsonObject(list.out)[QStringLiteral("runs")].toArray()) {
      const std::int64_t id = run[QStringLiteral("run_id")].toInteger(-1);
      s.ids.push_back(id);
      s.study[id] = run[QStringLiteral("study")].toString();
    }
    std::sort(s.ids.begin(), s.ids.end());
    if (!s.ids.empty()) s.report = QDir(s.out).filePath(QStringLiteral("paper-%1").arg(s.ids.front()));
  }
  static void TearDownTestSuite() { shared_.reset(); }

  void SetUp() override {
    ASSERT_EQ(s().run.exitCode, 0) << s().run.err.toStdString();
    ASSERT_EQ(s().ids.size(), 3u) << "koopinv run paper stores paper-nominal, paper-disturbed and paper-monte-carlo";
  }
  static const Shared& s() { return *shared_; }
  static QString reportFile(const QString& name) { return QDir(s().report).filePath(name); }
  static std::int64_t idOf(const QString& study) {
    for (const auto& [id, name] : s().study)
      if (name == study) return id;
    ADD_FAILURE() << "no run of " << study.toStdString();
    return -1;
  }
};
std::unique_ptr<PaperReport::Shared> PaperReport::shared_;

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
  // Figure pages carry plots: 7 to 11% ink, much more than their captions alone (about 1%).
  for (const int p : figurePages) EXPECT_GT(inkFraction(images[p]), 0.04) << "figure page " << p + 1;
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

TEST_F(PaperReport, ReportRendersByteIdenticalFilesDatedByTheStoredRuns) {
  // `koopinv report` twice into two folders, and the report `run` rendered: the same bytes.
  // The second runs in another time zone (+05:30, a date field of another length): koopinv
  // works in UTC itself (Qt writes the PDF date in local time).
  QStringList arguments = QStringList{QStringLiteral("report")} + idArguments(s().ids) + QStringList{QStringLiteral("--db"), s().db};
  const Outcome a = koopinvIn(s().dir.path(), arguments + QStringList{QStringLiteral("--out"), QStringLiteral("A")});
  const Outcome b = koopinvIn(s().dir.path(), arguments + QStringList{QStringLiteral("--out"), QStringLiteral("B")},
                            {{QStringLiteral("TZ"), QStringLiteral("IST-5:30")}});
  ASSERT_EQ(a.exitCode, 0) << a.err.toStdString();
  ASSERT_EQ(b.exitCode, 0) << b.err.toStdString();
  const QString folder = QStringLiteral("paper-%1").arg(s().ids.front());
  const QString dirA = s().dir.filePath(QStringLiteral("A/") + folder), dirB = s().dir.filePath(QStringLiteral("B/") + folder);
  EXPECT_EQ(a.out.trimmed(), QStringLiteral("A/%1/report.pdf").arg(folder).toUtf8());
  const QStringList files = filesIn(dirA);
  ASSERT_GE(files.size(), 17);
  EXPECT_EQ(filesIn(dirB), files);
  EXPECT_EQ(filesIn(s().report), files);
  for (const QString& name : files) {
    const QByteArray bytes = readFile(QDir(dirA).filePath(name));
    EXPECT_TRUE(bytes == readFile(QDir(dirB).filePath(name))) << name.toStdString() << " differs between two reports";
    EXPECT_TRUE(bytes == readFile(QDir(s().report).filePath(name))) << name.toStdString() << " differs from the report of `run`";
  }

  // The PDFs are dated by the newest run's finished time (runs show --json, to the second).
  QDateTime newestTime;
  for (const std::int64_t id : s().ids) newestTime = std::max(newestTime, finishedAtTime(s().dir.path(), s().db, id));
  ASSERT_TRUE(newestTime.isValid());
  const QString newest = newestTime.toString(Qt::ISODate);
  for (const QString& name : files) {
    if (!name.endsWith(QStringLiteral(".pdf"))) continue;
    EXPECT_EQ(pdfCreationDate(QDir(dirA).filePath(name)), newest) << name.toStdString();
  }

  // A report of one run carries that run's finished time.
  const std::int64_t disturbed = idOf(QStringLiteral("paper-disturbed"));
  const Outcome one = koopinvIn(s().dir.path(), {QStringLiteral("report"), QString::number(disturbed), QStringLiteral("--format"),
                                               QStringLiteral("pdf"), QStringLiteral("--db"), s().db, QStringLiteral("--out"), QStringLiteral("C")});
  ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
  const QString single = s().dir.filePath(QStringLiteral("C/paper-disturbed-%1/report.pdf").arg(disturbed));
  EXPECT_EQ(pdfCreationDate(single), finishedAt(s().dir.path(), s().db, disturbed));
}

// =============================================================================================
// `koopinv report` and `run`'s report options, on the short paper-nominal study.

/// A temporary folder with one stored paper-nominal run.
struct NominalRun {
  QTemporaryDir dir;
  QString db;
  std::int64_t id = -1;
  NominalRun() {
    db = dir.filePath(QStringLiteral("F.sqlite"));
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), db,
                                             QStringLiteral("--no-report"), QStringLiteral("--json")});
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
    EXPECT_EQ(ids.size(), 1u);
    if (!ids.empty()) id = ids.front();
  }
  Outcome report(const QString& out, const QStringList& more = {}) const {
    return koopinvIn(dir.path(), QStringList{QStringLiteral("report"), QString::number(id), QStringLiteral("--db"), db,
                                           QStringLiteral("--out"), out} + more);
  }
  QString folder(const QString& out) const { return dir.filePath(out + QStringLiteral("/paper-nominal-%1").arg(id)); }
};

TEST(ReportCommand, FormatChoosesTheFiles) {
  const NominalRun run;
  ASSERT_GT(run.id, 0);
  const Outcome pdf = run.report(QStringLiteral("P"), {QStringLiteral("--format"), QStringLiteral("pdf")});
  const Outcome png = run.report(QStringLiteral("G"), {QStringLiteral("--format"), QStringLiteral("png")});
  const Outcome all = run.report(QStringLiteral("A"), {QStringLiteral("--format"), QStringLiteral("all")});
  const Outcome byDefault = run.report(QStringLiteral("D"));
  for (const Outcome* o : {&pdf, &png, &all, &byDefault}) ASSERT_EQ(o->exitCode, 0) << o->err.toStdString();

  const QStringList pdfFiles = filesIn(run.folder(QStringLiteral("P")));
  const QStringList pngFiles = filesIn(run.folder(QStringLiteral("G")));
  const QStringList allFiles = filesIn(run.folder(QStringLiteral("A")));
  ASSERT_FALSE(pdfFiles.isEmpty());
  ASSERT_FALSE(pngFiles.isEmpty());
  EXPECT_TRUE(pdfFiles.contains(QStringLiteral("report.pdf")));
  EXPECT_FALSE(pngFiles.contains(QStringLiteral("report.pdf")));
  // Besides the format asked for, only each figure's sidecar <figure>.json (reports/report.h).
  const auto only = [](const QStringList& names, const QString& suffix) {
    QStringList kept;
    for (const QString& name : names)
      if (name.endsWith(suffix)) kept << name;
    return kept;
  };
  EXPECT_EQ(only(pdfFiles, QStringLiteral(".pdf")).size() + only(pdfFiles, QStringLiteral(".json")).size(), pdfFiles.size()) << pdfFiles.join(' ').toStdString();
  EXPECT_EQ(only(pngFiles, QStringLiteral(".png")).size() + only(pngFiles, QStringLiteral(".json")).size(), pngFiles.size()) << pngFiles.join(' ').toStdString();
  // The same figures each way: tracking, error and identification of the one case.
  QStringList pdfStems, pngStems, sidecarStems;
  for (const FigureName& f : figureStems(pdfFiles, QStringLiteral(".pdf"))) pdfStems << f.stem;
  for (const FigureName& f : figureStems(pngFiles, QStringLiteral(".png"))) pngStems << f.stem;
  for (const FigureName& f : figureStems(allFiles, QStringLiteral(".json"))) sidecarStems << f.stem;
  EXPECT_EQ(pdfStems.size(), only(pdfFiles, QStringLiteral(".pdf")).size() - 1);
  EXPECT_EQ(pngStems, pdfStems);
  EXPECT_EQ(sidecarStems, pdfStems);
  EXPECT_GE(pngStems.size(), 3);
  std::set<QString> both(pdfFiles.begin(), pdfFiles.end());
  both.insert(pngFiles.begin(), pngFiles.end());
  EXPECT_EQ(std::set<QString>(allFiles.begin(), allFiles.end()), both);
  EXPECT_EQ(filesIn(run.folder(QStringLiteral("D"))), allFiles) << "the default format is all";
  // Each format writes the same bytes as `all`.
  for (const QString& name : pdfFiles)
    EXPECT_TRUE(readFile(QDir(run.folder(QStringLiteral("P"))).filePath(name)) == readFile(QDir(run.folder(QStringLiteral("A"))).filePath(name))) << name.toStdString();
  for (const QString& name : pngFiles)
    EXPECT_TRUE(readFile(QDir(run.folder(QStringLiteral("G"))).filePath(name)) == readFile(QDir(run.folder(QStringLiteral("A"))).filePath(name))) << name.toStdString();

  // stdout names the main file: report.pdf, or the folder when there is none.
  EXPECT_EQ(pdf.out.trimmed(), QStringLiteral("P/paper-nominal-%1/report.pdf").arg(run.id).toUtf8());
  EXPECT_EQ(all.out.trimmed(), QStringLiteral("A/paper-nominal-%1/report.pdf").arg(run.id).toUtf8());
  EXPECT_EQ(png.out.trimmed(), QStringLiteral("G/paper-nominal-%1").arg(run.id).toUtf8());
}

TEST(ReportCommand, BadFormatAndUnknownRunsAreRefused) {
  const NominalRun run;
  ASSERT_GT(run.id, 0);
  const QStringList before = entriesIn(run.dir.path());

  const Outcome bad = run.report(QStringLiteral("X"), {QStringLiteral("--format"), QStringLiteral("x")});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(bad.err.contains("--format: expected pdf, png or all, got 'x'")) << bad.err.toStdString();
  const Outcome upper = run.report(QStringLiteral("X"), {QStringLiteral("--format"), QStringLiteral("PDF")});
  EXPECT_EQ(upper.exitCode, 2);
  EXPECT_TRUE(upper.err.contains("--format: expected pdf, png or all, got 'PDF'")) << upper.err.toStdString();

  const Outcome unknown = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("999"), QStringLiteral("--db"), run.db,
                                                   QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(unknown.err.contains("999")) << "the message names the id: " << unknown.err.toStdString();
  // One unknown id among known ones refuses the whole report.
  const Outcome mixed = koopinvIn(run.dir.path(), {QStringLiteral("report"), QString::number(run.id), QStringLiteral("998"),
                                                 QStringLiteral("--db"), run.db, QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(mixed.exitCode, 2);
  EXPECT_TRUE(mixed.err.contains("998")) << mixed.err.toStdString();

  const Outcome none = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("--db"), run.db, QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(none.exitCode, 2);
  EXPECT_TRUE(none.err.contains("expected one or more run ids")) << none.err.toStdString();
  const Outcome word = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("one"), QStringLiteral("--db"), run.db,
                                                QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(word.exitCode, 2);
  const Outcome noDatabase = koopinvIn(run.dir.path(), {QStringLiteral("report"), QString::number(run.id), QStringLiteral("--db"),
                                                      run.dir.filePath(QStringLiteral("missing.sqlite")), QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(noDatabase.exitCode, 2) << noDatabase.err.toStdString();
  // Nothing was written: no report folder, no database created.
  EXPECT_EQ(entriesIn(run.dir.path()), before);
}

TEST(RunReportOptions, NoReportAndNoStoreWriteNoReport) {
  {
    // --no-report: the run is stored, no report folder appears (default --out is koopinv-out).
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"),
                                             QStringLiteral("F.sqlite"), QStringLiteral("--no-report")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_FALSE(run.err.contains("report:")) << run.err.toStdString();
    const QStringList entries = entriesIn(dir.path());
    EXPECT_TRUE(entries.contains(QStringLiteral("F.sqlite")));
    for (const QString& entry : entries) EXPECT_FALSE(QFileInfo(dir.filePath(entry)).isDir()) << "a folder appeared: " << entry.toStdString();
  }
  {
    // Without --out the report goes to koopinv-out/ in the working directory.
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), QStringLiteral("F.sqlite")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("koopinv: report: koopinv-out/paper-nominal-1/report.pdf")) << run.err.toStdString();
    EXPECT_TRUE(QFileInfo(dir.filePath(QStringLiteral("koopinv-out/paper-nominal-1/report.pdf"))).isFile());
  }
  {
    // --no-store: neither database (not even $KOOPINV_DB) nor report: the folder stays empty.
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-store")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_EQ(entriesIn(dir.path()), QStringList{});
    EXPECT_FALSE(run.err.contains("report:")) << run.err.toStdString();
  }
  {
    // --out with --no-report or --no-store is a contradiction: exit 2 before anything is done.
    QTemporaryDir dir;
    const Outcome noReport = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), QStringLiteral("F.sqlite"),
                                                  QStringLiteral("--out"), QStringLiteral("X"), QStringLiteral("--no-report")});
    EXPECT_EQ(noReport.exitCode, 2);
    EXPECT_TRUE(noReport.err.contains("--out")) << noReport.err.toStdString();
    EXPECT_TRUE(noReport.err.contains("--no-report")) << noReport.err.toStdString();
    const Outcome noStore = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--out"),
                                                 QStringLiteral("X"), QStringLiteral("--no-store")});
    EXPECT_EQ(noStore.exitCode, 2);
    EXPECT_TRUE(noStore.err.contains("--out")) << noStore.err.toStdString();
    EXPECT_EQ(entriesIn(dir.path()), QStringList{}) << "nothing is stored or rendered for refused options";
  }
}

// =============================================================================================
// A report never recomputes: change the stored series, and the figure follows.

TEST(ReportFromStore, FigureShowsTheStoredSeriesNotARecomputedOne) {
  QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--db"), db,
                                           QStringLiteral("--no-report"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
  ASSERT_EQ(ids.size(), 1u);
  const std::int64_t id = ids.front();
  EXPECT_EQ(entriesIn(dir.path()), QStringList{QStringLiteral("F.sqlite")}) << "--no-report rendered something";
  const QStringList report{QStringLiteral("report"), QString::number(id), QStringLiteral("--db"), db, QStringLiteral("--format"), QStringLiteral("png")};
  const Outcome before = koopinvIn(dir.path(), report + QStringList{QStringLiteral("--out"), QStringLiteral("before")});
  ASSERT_EQ(before.exitCode, 0) << before.err.toStdString();

  // Behind koopinv's back: the stored y_d becomes a copy of the stored input u (another
  // sinusoid: half the amplitude, another phase), and the measured y becomes zeros.
  std::vector<double> t, u;
  {
    koopinv::testing::RawFile raw(db);
    t = raw.series(id, QStringLiteral("default"), "t");
    u = raw.series(id, QStringLiteral("default"), "u");
    ASSERT_GT(t.size(), 1000u);
    ASSERT_EQ(u.size(), t.size());
    const std::int64_t count = static_cast<std::int64_t>(t.size());
    EXPECT_EQ(raw.integer("UPDATE series SET data = (SELECT s.data FROM series s WHERE s.case_id = series.case_id AND s.name = 'u') "
                          "WHERE name = 'y_d' AND case_id IN (SELECT id FROM cases WHERE run_id = ?1) RETURNING count", id),
              count);
    EXPECT_EQ(raw.integer("UPDATE series SET data = zeroblob(8 * count) WHERE name = 'y' AND "
                          "case_id IN (SELECT id FROM cases WHERE run_id = ?1) RETURNING count", id),
              count);
  }
  const Outcome after = koopinvIn(dir.path(), report + QStringList{QStringLiteral("--out"), QStringLiteral("after")});
  ASSERT_EQ(after.exitCode, 0) << after.err.toStdString();

  const QString folder = QStringLiteral("paper-disturbed-%1/").arg(id);
  const QImage trackingBefore = loadPng(dir.filePath(QStringLiteral("before/") + folder + QStringLiteral("fig1-tracking.png")));
  const QImage trackingAfter = loadPng(dir.filePath(QStringLiteral("after/") + folder + QStringLiteral("fig1-tracking.png")));
  ASSERT_EQ(trackingBefore.size(), QSize(1600, 1000));
  ASSERT_EQ(trackingAfter.size(), QSize(1600, 1000));
  EXPECT_GT(differingPixels(trackingBefore, trackingAfter), 20000) << "the figure does not show the changed series";

  // The dashed y_d curve where the stored values say: sin(0.1 t) before (tolerance as in
  // TrackingFigureDrawsTheDesiredOutputWhereTheDataSays), the stored u after. The references for
  // u are its extremes on [5, 60] s, left of the legend; the grid step is 0.01 s.
  {
    SCOPED_TRACE("before");
    expectCurveFollows(trackingBefore, 0.0, 100.0, [](double time) { return std::sin(0.1 * time); }, {5 * kPi, 15 * kPi},
                       {10 * kPi, 20 * kPi, 25 * kPi, 20.0, 40.0, 90.0}, 3.0);
  }
  {
    SCOPED_TRACE("after");
    const auto stored = [&](double time) {
      const auto k = static_cast<std::size_t>(std::lround(time / (t[1] - t[0])));
      return u[std::min(k, u.size() - 1)];
    };
    const auto first = std::find_if(t.begin(), t.end(), [](double time) { return time >= 5.0; }) - t.begin();
    const auto last = std::find_if(t.begin(), t.end(), [](double time) { return time >= 60.0; }) - t.begin();
    const auto low = std::min_element(u.begin() + first, u.begin() + last) - u.begin();
    const auto high = std::max_element(u.begin() + first, u.begin() + last) - u.begin();
    ASSERT_GT(u[static_cast<std::size_t>(high)] - u[static_cast<std::size_t>(low)], 0.5) << "u is not the sinusoid this test expects";
    expectCurveFollows(trackingAfter, 0.0, 100.0, stored, {t[static_cast<std::size_t>(low)], t[static_cast<std::size_t>(high)]},
                       {10 * kPi, 20 * kPi, 25 * kPi, 20.0, 40.0, 90.0}, 3.0);
  }

  // The measured y: before, a noisy band along the sinusoid over hundreds of rows; after, a
  // flat line: nearly all its pixels on a few rows (the rest is its sample in the legend).
  // Measured: 9% of the blue pixels in the fullest band of 7 rows before, 97% after.
  const auto blueRows = [](const QImage& image) {
    std::map<int, long> rows;
    long total = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if (isMeasuredBlue(image.pixel(x, y))) ++rows[y], ++total;
    long best = 0;  // the most blue pixels in any band of 7 rows
    for (const auto& [row, count] : rows) {
      long band = 0;
      for (int r = row; r < row + 7; ++r) band += rows.count(r) ? rows.at(r) : 0;
      best = std::max(best, band);
    }
    return std::pair<double, long>{total ? double(best) / total : 0.0, total};
  };
  const auto [bandBefore, totalBefore] = blueRows(trackingBefore);
  const auto [bandAfter, totalAfter] = blueRows(trackingAfter);
  EXPECT_GT(totalBefore, 5000);
  EXPECT_GT(totalAfter, 1000);
  EXPECT_LT(bandBefore, 0.3) << "y was drawn flat before the change";
  EXPECT_GT(bandAfter, 0.8) << "y = 0 stored, but the figure does not draw it flat";

  // The figure's sidecar records the plotted y_d: the stored values (now u), bit for bit.
  {
    const QJsonObject sidecar = jsonObject(readFile(dir.filePath(QStringLiteral("after/") + folder + QStringLiteral("fig1-tracking.json"))));
    bool found = false;
    for (const QJsonValue& series : sidecar[QStringLiteral("series")].toArray()) {
      if (!series[QStringLiteral("name")].toString().endsWith(QStringLiteral("y_d"))) continue;
      found = true;
      const std::vector<double> values = sidecarValues(series.toObject());
      ASSERT_EQ(values.size(), u.size());
      for (std::size_t i = 0; i < u.size(); ++i) ASSERT_EQ(values[i], u[i]) << "sample " << i;
    }
    EXPECT_TRUE(found) << "no y_d series in the sidecar of fig1-tracking";
  }

  // K and the singular values were not touched: the identification figure is the same file.
  const QStringList names = filesIn(dir.filePath(QStringLiteral("before/") + folder));
  EXPECT_EQ(filesIn(dir.filePath(QStringLiteral("after/") + folder)), names);
  for (const QString& name : names) {
    if (!name.endsWith(QStringLiteral("-identification.png"))) continue;
    EXPECT_TRUE(readFile(dir.filePath(QStringLiteral("before/") + folder + name)) == readFile(dir.filePath(QStringLiteral("after/") + folder + name)))
        << name.toStdString();
  }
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
