// SPDX-License-Identifier: GPL-3.0-or-later
// reports/figure_compare: the pixel metrics against hand computations, the diff image, the data
// check of sidecars, the checks of files on opening, PDF rasterisation, and the calibration of
// the default tolerance on the project's own figures (real QCustomPlot rendering of the paper's
// Figure 1, from a real run of paper-disturbed).
//
// The program has its own main(): it chooses the offscreen platform unless one is set, builds
// the QApplication (QCustomPlot is a QWidget) and registers the bundled fonts.

#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <QApplication>
#include <QBuffer>
#include <QCryptographicHash>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QPainter>
#include <QTemporaryDir>
#include <QtEndian>

#include <qcustomplot.h>

#include "app/study/study_file.h"
#include "common/errors.h"
#include "core/study.h"
#include "reports/compare/figure_compare.h"
#include "reports/figure_export.h"
#include "reports/figures/figures.h"
#include "reports/sidecar.h"
#include "reports/style.h"

// GoogleTest prints Qt's strings readably in failure messages (found by ADL).
QT_BEGIN_NAMESPACE
inline void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
QT_END_NAMESPACE

namespace koopinv::reports {
namespace {

void writeFile(const QString& path, const QByteArray& bytes) {
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(file.write(bytes), bytes.size());
}

QImage filled(int w, int h, QColor colour, QImage::Format format = QImage::Format_RGB32) {
  QImage image(w, h, format);
  image.fill(colour);
  return image;
}

// --- the pixel metrics ------------------------------------------------------------------------

TEST(ComparePixels, RmsIsTheRootMeanSquareOverTheThreeChannelsOfOpaqueImages) {
  // 4 x 5 pixels, one pixel changed by (30, 40, 0): RMS = sqrt((900 + 1600) / (20 * 3)).
  const QImage a = filled(4, 5, QColor(100, 100, 100));
  QImage b = a;
  b.setPixelColor(2, 3, QColor(130, 60, 100));
  const PixelComparison p = comparePixels(a, b);
  EXPECT_TRUE(p.sameSize);
  EXPECT_DOUBLE_EQ(p.rms, std::sqrt(2500.0 / 60.0));
  EXPECT_EQ(p.maxDifference, 40);
  EXPECT_EQ(p.differingPixels, 1);
  EXPECT_DOUBLE_EQ(p.differingFraction, 1.0 / 20.0);
  EXPECT_EQ(p.changedRegion, QRect(2, 3, 1, 1));
  // Symmetric, and zero against itself.
  EXPECT_DOUBLE_EQ(comparePixels(b, a).rms, p.rms);
  EXPECT_EQ(comparePixels(a, a).rms, 0.0);
  EXPECT_TRUE(comparePixels(a, a).changedRegion.isEmpty());
}

TEST(ComparePixels, AlphaCountsAsAFourthChannelOnlyWhenAnImageIsTranslucent) {
  const QImage a = filled(2, 2, QColor(0, 0, 0, 255), QImage::Format_ARGB32);
  QImage b = a;
  b.setPixelColor(0, 0, QColor(0, 0, 0, 155));  // alpha 255 -> 155, colour unchanged
  const PixelComparison p = comparePixels(a, b);
  EXPECT_DOUBLE_EQ(p.rms, std::sqrt(100.0 * 100.0 / (4 * 4)));
  EXPECT_EQ(p.maxDifference, 100);
  // An opaque image in a format with alpha is compared on three channels.
  QImage c = a;
  c.setPixelColor(1, 1, QColor(60, 0, 0, 255));
  EXPECT_DOUBLE_EQ(comparePixels(a, c).rms, std::sqrt(3600.0 / (4 * 3)));
}

TEST(ComparePixels, ImagesOfDifferentSizesAreNotCompared) {
  const PixelComparison p = comparePixels(filled(10, 10, Qt::white), filled(10, 9, Qt::white));
  EXPECT_FALSE(p.sameSize);
  EXPECT_EQ(p.referenceSize, QSize(10, 10));
  EXPECT_EQ(p.newSize, QSize(10, 9));
  EXPECT_EQ(p.differingPixels, 0);
}

TEST(DifferenceImage, GreysTheNewImageAndMarksStrongAndWeakChanges) {
  QImage a = filled(60, 40, QColor(0, 114, 178));
  QImage b = a;
  b.setPixelColor(30, 20, QColor(255, 255, 255));  // strong
  b.setPixelColor(31, 20, QColor(0, 114, 170));    // weak: 8 of 255
  const QImage diff = differenceImage(a, b);
  EXPECT_EQ(diff.size(), b.size());
  EXPECT_EQ(diff.pixel(30, 20), kDiffStrong);
  EXPECT_EQ(diff.pixel(31, 20), kDiffWeak);
  // Unchanged pixels are grey (r = g = b) and faded towards white.
  const QColor grey = diff.pixelColor(5, 5);
  EXPECT_EQ(grey.red(), grey.green());
  EXPECT_EQ(grey.green(), grey.blue());
  EXPECT_GT(grey.red(), qGray(b.pixel(5, 5)));
  // The frame surrounds the changed region (3 pixels wide in a small image, 6 pixels out) and
  // hides no change.
  EXPECT_EQ(diff.pixel(30 - 6, 20), kDiffFrame);
  EXPECT_EQ(diff.pixel(30 - 4, 20), kDiffFrame);
  EXPECT_EQ(diff.pixel(31 + 6, 20), kDiffFrame);
  EXPECT_NE(diff.pixel(30 - 3, 20), kDiffFrame);
  EXPECT_NE(diff.pixel(30 - 7, 20), kDiffFrame);
  EXPECT_EQ(diff.pixel(30, 20 - 6), kDiffFrame);
  // Identical images: nothing marked.
  const QImage none = differenceImage(a, a);
  for (int y = 0; y < none.height(); ++y)
    for (int x = 0; x < none.width(); ++x) ASSERT_EQ(qRed(none.pixel(x, y)), qBlue(none.pixel(x, y)));
}

// --- sidecars ---------------------------------------------------------------------------------

QJsonObject seriesJson(const QString& name, const std::vector<double>& values) {
  QByteArray bytes(static_cast<qsizetype>(8 * values.size()), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], 8);
    qToLittleEndian(bits, bytes.data() + 8 * i);
  }
  return QJsonObject{{QStringLiteral("name"), name},
                     {QStringLiteral("count"), static_cast<qint64>(values.size())},
                     {QStringLiteral("sha256"), QString::fromLatin1(QCryptographicHash::hash(bytes, QCryptographicHash::Sha256).toHex())},
                     {QStringLiteral("float64_le_base64"), QString::fromLatin1(bytes.toBase64())}};
}

QJsonObject sidecar(const std::vector<std::pair<QString, std::vector<double>>>& series,
                    const QString& renderer = QStringLiteral("koopinv 0.1.0 (abc)")) {
  QJsonArray array;
  for (const auto& [name, values] : series) array.append(seriesJson(name, values));
  return QJsonObject{{QStringLiteral("figure"), QStringLiteral("fig1-tracking")},
                     {QStringLiteral("series"), array},
                     {QStringLiteral("renderer"), renderer},
                     {QStringLiteral("font"), QStringLiteral("DejaVu Sans 2.37")}};
}

const std::vector<double> kT{0.0, 0.5, 1.0, 1.5};
const std::vector<double> kY{0.0, 0.25, 0.5, 0.75};

TEST(CompareSidecars, EqualSeriesAreIdenticalAndOtherFieldsAreNotes) {
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                           sidecar({{"default: t", kT}, {"default: y", kY}}, QStringLiteral("koopinv 0.2.0 (def)")),
                                           0.0);
  EXPECT_EQ(d.verdict, DataVerdict::identical);
  EXPECT_EQ(d.seriesCompared, 2);
  EXPECT_TRUE(d.differences.empty());
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].field, QStringLiteral("renderer"));
  EXPECT_EQ(d.notes[0].reference, QStringLiteral("\"koopinv 0.1.0 (abc)\""));
  EXPECT_EQ(d.notes[0].candidate, QStringLiteral("\"koopinv 0.2.0 (def)\""));
}

TEST(CompareSidecars, ALargestDifferenceIsFoundWithItsIndexAndTime) {
  std::vector<double> changed = kY;
  changed[1] += 1e-9;
  changed[2] -= 3e-6;
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                           sidecar({{"default: t", kT}, {"default: y", changed}}), 0.0);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 1u);
  const SeriesDifference& s = d.differences[0];
  EXPECT_EQ(s.name, QStringLiteral("default: y"));
  EXPECT_EQ(s.change, SeriesDifference::Change::values);
  EXPECT_EQ(s.index, 2);
  EXPECT_DOUBLE_EQ(s.maxAbsDifference, std::abs(changed[2] - kY[2]));
  EXPECT_EQ(s.referenceValue, 0.5);
  EXPECT_EQ(s.newValue, changed[2]);
  ASSERT_TRUE(s.t.has_value());
  EXPECT_EQ(*s.t, 1.0);
  EXPECT_EQ(s.differingValues, 2);

  // Within a stated tolerance: the same names and counts, every |a - b| <= it.
  const DataComparison loose = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}}),
                                               sidecar({{"default: t", kT}, {"default: y", changed}}), 1e-5);
  EXPECT_EQ(loose.verdict, DataVerdict::withinTolerance);
  EXPECT_TRUE(loose.differences.empty());
  EXPECT_DOUBLE_EQ(loose.maxAbsDifference, std::abs(changed[2] - kY[2]));
}

TEST(CompareSidecars, AddedRemovedAndRecountedSeriesDiffer) {
  const DataComparison d = compareSidecars(sidecar({{"default: t", kT}, {"default: y", kY}, {"old", kY}}),
                                           sidecar({{"default: t", {0.0, 0.5, 1.0}}, {"default: y", kY}, {"new", kY}}), 1.0);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 3u);
  EXPECT_EQ(d.differences[0].name, QStringLiteral("default: t"));
  EXPECT_EQ(d.differences[0].change, SeriesDifference::Change::count);
  EXPECT_EQ(d.differences[0].referenceCount, 4);
  EXPECT_EQ(d.differences[0].newCount, 3);
  EXPECT_EQ(d.differences[1].change, SeriesDifference::Change::removed);
  EXPECT_EQ(d.differences[1].name, QStringLiteral("old"));
  EXPECT_EQ(d.differences[2].change, SeriesDifference::Change::added);
  EXPECT_EQ(d.differences[2].name, QStringLiteral("new"));
}

TEST(CompareSidecars, NanAgainstNanIsEqualAndNanAgainstANumberIsInfinitelyFar) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(compareSidecars(sidecar({{"y", {1.0, nan}}}), sidecar({{"y", {1.0, nan}}}), 0.0).verdict, DataVerdict::identical);
  const DataComparison d = compareSidecars(sidecar({{"y", {1.0, nan}}}), sidecar({{"y", {1.0, 2.0}}}), 1e300);
  EXPECT_EQ(d.verdict, DataVerdict::differs);
  ASSERT_EQ(d.differences.size(), 1u);
  EXPECT_TRUE(std::isinf(d.differences[0].maxAbsDifference));
  EXPECT_EQ(d.differences[0].index, 1);
  // Signed zeros have other bytes but the same value: within tolerance, even at 0.
  EXPECT_EQ(compareSidecars(sidecar({{"y", {0.0}}}), sidecar({{"y", {-0.0}}}), 0.0).verdict, DataVerdict::withinTolerance);
}

TEST(ReadSidecar, NamesTheFileAndTheFieldThatIsWrong) {
  const QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("fig1.json"));
  const auto message = [&](const QByteArray& bytes) {
    writeFile(path, bytes);
    try {
      readSidecar(path);
    } catch (const InputError& error) {
      return QString::fromUtf8(error.what());
    }
    return QString();
  };
  EXPECT_TRUE(message("{\"series\": [").startsWith(path + QStringLiteral(": not a JSON document")));
  EXPECT_EQ(message("{\"figure\": 1}"), path + QStringLiteral(": not a koopinv figure sidecar (expected a \"series\" array)"));
  QJsonObject bad = seriesJson(QStringLiteral("y"), {1.0, 2.0});
  bad[QStringLiteral("count")] = 3;
  EXPECT_EQ(message(QJsonDocument(QJsonObject{{QStringLiteral("series"), QJsonArray{bad}}}).toJson()),
            path + QStringLiteral(": series[0].float64_le_base64: holds 16 bytes, expected 8 x count = 24"));
  QJsonObject edited = seriesJson(QStringLiteral("y"), {1.0, 2.0});
  edited[QStringLiteral("float64_le_base64")] = seriesJson(QStringLiteral("y"), {1.0, 2.5})[QStringLiteral("float64_le_base64")];
  EXPECT_EQ(message(QJsonDocument(QJsonObject{{QStringLiteral("series"), QJsonArray{edited}}}).toJson()),
            path + QStringLiteral(": series[0].sha256: does not match the values of float64_le_base64 (was the sidecar edited?)"));
  EXPECT_EQ(message(QJsonDocument(sidecar({{"y", kY}})).toJson()), QString());
}

// --- files ------------------------------------------------------------------------------------

QString errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const FigureFileError& error) {
    return QString::fromUtf8(error.what());
  }
  return QString();
}

TEST(FigureFile, ATruncatedPngIsNamedAsTruncated) {
  const QTemporaryDir dir;
  const QByteArray png = pngBytes(filled(200, 100, Qt::darkCyan));
  const QString whole = dir.filePath(QStringLiteral("whole.png")), cut = dir.filePath(QStringLiteral("cut.png"));
  writeFile(whole, png);
  writeFile(cut, png.left(png.size() - 20));
  EXPECT_EQ(FigureFile(whole).page(0).size(), QSize(200, 100));
  const QString message = errorOf([&] { FigureFile file(cut); });
  EXPECT_TRUE(message.startsWith(cut + QStringLiteral(": truncated PNG: the file ends at byte %1").arg(png.size() - 20)))
      << message.toStdString();
  EXPECT_TRUE(message.contains(QStringLiteral("before the IEND chunk"))) << message.toStdString();
}

TEST(FigureFile, FilesThatAreNoFiguresAreRefusedWithTheirName) {
  const QTemporaryDir dir;
  const QString text = dir.filePath(QStringLiteral("notes.txt")), fake = dir.filePath(QStringLiteral("fake.png"));
  const QString pdf = dir.filePath(QStringLiteral("cut.pdf")), empty = dir.filePath(QStringLiteral("empty.png"));
  writeFile(text, "hello\n");
  writeFile(fake, "GIF89a....");
  writeFile(pdf, "%PDF-1.4\n1 0 obj\n<<");
  writeFile(empty, "");
  EXPECT_EQ(errorOf([&] { FigureFile f(text); }), text + QStringLiteral(": not a PNG or PDF file (expected a figure: a PNG image or a PDF)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(fake); }), fake + QStringLiteral(": not a PNG image (it does not start with the PNG signature)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(empty); }), empty + QStringLiteral(": not a PNG image (the file is empty)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(pdf); }),
            pdf + QStringLiteral(": truncated PDF: the file (19 bytes) does not end with the %%EOF marker"));
  EXPECT_EQ(errorOf([&] { FigureFile f(dir.filePath(QStringLiteral("none.png"))); }),
            dir.filePath(QStringLiteral("none.png")) + QStringLiteral(": no such file or directory"));
}

/// A one-page PDF of a figure, as koopinv writes them.
QByteArray figurePdf(const QString& path, const std::function<void(QCustomPlot&)>& draw) {
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  draw(plot);
  savePdf(plot, path, style().logicalSize, QStringLiteral("test"), QDateTime(QDate(2026, 1, 2), QTime(3, 4, 5), Qt::UTC));
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly));
  return file.readAll();
}

TEST(FigureFile, PdfPagesAreRasterisedAt100DpiAndDeterministically) {
  const QTemporaryDir dir;
  const auto draw = [](QCustomPlot& plot) {
    plot.addGraph();
    plot.graph(0)->setData({0, 1, 2, 3}, {0, 1, 0, 1});
    plot.xAxis->setRange(0, 3);
    plot.yAxis->setRange(-0.5, 1.5);
  };
  const QString a = dir.filePath(QStringLiteral("a.pdf")), b = dir.filePath(QStringLiteral("b.pdf"));
  figurePdf(a, draw);
  figurePdf(b, [&](QCustomPlot& plot) {
    draw(plot);
    plot.graph(0)->setData({0, 1, 2, 3}, {0, 1, 0.5, 1});
  });
  const FigureFile file(a);
  EXPECT_EQ(file.kind(), FigureKind::pdf);
  ASSERT_EQ(file.pageCount(), 1);
  // 800 x 500 logical pixels at 96 dpi is 600 x 375 pt; at 100 dpi 833 x 521 pixels.
  EXPECT_EQ(file.page(0).size(), QSize(833, 521));
  EXPECT_EQ(comparePixels(file.page(0), FigureFile(a).page(0)).differingPixels, 0);
  const FigureComparison same = compareFigureFiles(a, a, {});
  EXPECT_TRUE(same.pixelsIdentical);
  EXPECT_FALSE(same.differs);
  const FigureComparison changed = compareFigureFiles(a, b, {});
  EXPECT_TRUE(changed.differs);
  ASSERT_EQ(changed.pages.size(), 1u);
  EXPECT_GT(changed.pages[0].pixels.rms, kDefaultTolerance);
  EXPECT_FALSE(changed.pages[0].diffPng.isEmpty());
}

// --- calibration of the default tolerance ------------------------------------------------------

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
/// reports/figure_compare.h) and kept for the other assertions of the test.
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
// small elements are rasterisation noise: below.
TEST(Calibration, SubPixelDriftIsBelowTheDefaultTolerance) {
  EXPECT_GT(subPixel(0.05), 0.0);
  EXPECT_LT(subPixel(0.05), kDefaultTolerance);
  EXPECT_LT(subPixel(0.1), kDefaultTolerance);
  EXPECT_GT(kDefaultTolerance, 1.15 * subPixel(0.1));
  EXPECT_GT(subPixel(0.25), kDefaultTolerance);  // a quarter pixel is as much as a curve moved by one
  EXPECT_LT(tracking("Figure 1, antialiasing of the window shading off", antialiasingOff(QCP::aeItems)), kDefaultTolerance);
  EXPECT_LT(tracking("Figure 1, antialiasing of the zero line on", antialiasingOn(QCP::aeZeroLine)), kDefaultTolerance);
  EXPECT_LT(tracking("Figure 1, antialiasing of the legend on", antialiasingOn(QCP::aeLegend)), kDefaultTolerance);
}

// Decision: antialiasing switched for the curves or for everything changes the dense figures of
// koopinv more than moving a curve by one pixel does, so no tolerance can pass it and still catch
// that move. It is above the default, on purpose: the pixel check fails, and the data check says
// "data identical" (the rendering alone changed) with the sidecar fields that changed.
TEST(Calibration, AntialiasingSwitchedForTheCurvesOrEverythingIsAboveTheDefaultTolerance) {
  const Figures& f = figures();
  EXPECT_GT(tracking("Figure 1, antialiasing of the curves off", antialiasingOff(QCP::aePlottables)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of everything off", antialiasingOff(QCP::aeAll)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of everything on", antialiasingOn(QCP::aeAll)), curveShift());
  EXPECT_GT(tracking("Figure 1, antialiasing of the grid on", antialiasingOn(QCP::aeGrid)), kDefaultTolerance);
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

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  ::testing::InitGoogleTest(&argc, argv);
  QApplication app(argc, argv);
  koopinv::reports::registerFonts();
  return RUN_ALL_TESTS();
}

