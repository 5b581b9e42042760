// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/figure_comparison: two figure files compared by their pixels and their
// sidecars, the problems that make them differ, their description in words, and the RMS text.

#include <gtest/gtest.h>

#include <QDir>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "common/errors.h"
#include "reports/base/figure_export.h"
#include "reports/compare/figure_comparison.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::filled;
using testing::sidecar;
using testing::writeFileIn;

/// A figure <dir>/<name>.png, with a sidecar of `y` unless `y` is empty.
QString figure(const QTemporaryDir& dir, const QString& name, const QImage& image, const std::vector<double>& y) {
  const QString path = dir.filePath(name + QStringLiteral(".png"));
  writeFileIn(path, encodePng(image));
  if (!y.empty())
    writeFileIn(dir.filePath(name + QStringLiteral(".json")), QJsonDocument(sidecar({{"c: t", {0.0, 1.0, 2.0}}, {"c: y", y}})).toJson());
  return path;
}

TEST(CompareFigureFiles, SamePixelsAndDataAreIdentical) {
  const QTemporaryDir dir;
  const QImage image = filled(40, 30, Qt::darkCyan);
  const FigureComparison c = compareFigureFiles(figure(dir, QStringLiteral("a"), image, {1.0, 2.0, 3.0}),
                                                figure(dir, QStringLiteral("b"), image, {1.0, 2.0, 3.0}), {});
  EXPECT_FALSE(c.differs);
  EXPECT_TRUE(c.pixelsIdentical);
  EXPECT_TRUE(c.problems.isEmpty());
  ASSERT_TRUE(c.data.has_value());
  EXPECT_EQ(c.data->verdict, DataVerdict::identical);
  EXPECT_EQ(c.referenceSidecar, dir.filePath(QStringLiteral("a.json")));
  ASSERT_EQ(c.pages.size(), 1u);
  EXPECT_TRUE(c.pages[0].diffPng.isEmpty());
  EXPECT_FALSE(c.pages[0].images.thumbnail.isEmpty());
  EXPECT_EQ(describeComparison(c),
            (QStringList{QStringLiteral("pixels identical (40 x 30)"), QStringLiteral("data identical (2 series, every hash equal)")}));
}

TEST(CompareFigureFiles, PngFilesOfTheSameBytesAreIdenticalUndecodedAndShownByThemselves) {
  const QTemporaryDir dir;
  const QImage image = filled(900, 30, Qt::darkCyan);
  const QString a = figure(dir, QStringLiteral("a"), image, {1.0, 2.0, 3.0});
  const QString b = figure(dir, QStringLiteral("b"), image, {1.0, 2.0, 3.0});
  const FigureComparison same = compareFigureFiles(a, b, {});
  EXPECT_TRUE(same.pixelsIdentical);
  ASSERT_EQ(same.pages.size(), 1u);
  EXPECT_EQ(same.pages[0].pixels.newSize, QSize(900, 30));
  EXPECT_EQ(same.pages[0].pixels.referenceSize, QSize(900, 30));
  EXPECT_EQ(same.pages[0].images.thumbnail, encodePng(image));  // the file, not a smaller copy
  EXPECT_EQ(describeComparison(same).front(), QStringLiteral("pixels identical (900 x 30)"));

  // The same pixels in other bytes (an RGBA file) are decoded and compared; the thumbnail is
  // made smaller.
  QImage withAlpha = image.convertToFormat(QImage::Format_ARGB32);
  const QString c = figure(dir, QStringLiteral("c"), withAlpha, {1.0, 2.0, 3.0});
  const FigureComparison decoded = compareFigureFiles(a, c, {});
  EXPECT_TRUE(decoded.pixelsIdentical);
  ASSERT_EQ(decoded.pages.size(), 1u);
  EXPECT_EQ(decoded.pages[0].pixels.newSize, QSize(900, 30));
  EXPECT_EQ(decoded.pages[0].pixels.differingPixels, 0);
  EXPECT_NE(decoded.pages[0].images.thumbnail, encodePng(image));
  EXPECT_FALSE(decoded.pages[0].images.thumbnail.isEmpty());
}

TEST(CompareFigureFiles, DataThatChangedBelowAnyPixelDiffers) {
  const QTemporaryDir dir;
  const QImage image = filled(40, 30, Qt::darkCyan);
  const FigureComparison c = compareFigureFiles(figure(dir, QStringLiteral("a"), image, {1.0, 2.0, 3.0}),
                                                figure(dir, QStringLiteral("b"), image, {1.0, 2.5, 3.0}), {});
  EXPECT_TRUE(c.differs);
  EXPECT_EQ(c.problems, QStringList{QStringLiteral("data differs")});
  const QStringList lines = describeComparison(c);
  ASSERT_EQ(lines.size(), 3);
  EXPECT_EQ(lines[1], QStringLiteral("data differs (2 series compared, data tolerance 0):"));
  EXPECT_EQ(lines[2], QStringLiteral("  \"c: y\": max |a - b| = 0.5 at index 1 (t = 1): 2 -> 2.5; 1 of 3 values differ"));
  // Within a data tolerance that covers it.
  CompareOptions loose;
  loose.dataTolerance = 0.5;
  const FigureComparison within = compareFigureFiles(c.reference, c.candidate, loose);
  EXPECT_FALSE(within.differs);
  EXPECT_EQ(within.data->verdict, DataVerdict::withinTolerance);
}

TEST(CompareFigureFiles, PixelsBeyondTheToleranceAndAMissingSidecarAreProblems) {
  const QTemporaryDir dir;
  QImage changed = filled(40, 30, Qt::white);
  for (int x = 0; x < 40; ++x) changed.setPixelColor(x, 10, Qt::black);  // one row of 30: RMS 255 / sqrt(30)
  const QString a = figure(dir, QStringLiteral("a"), filled(40, 30, Qt::white), {1.0, 2.0, 3.0});
  const QString b = figure(dir, QStringLiteral("b"), changed, {});
  const FigureComparison c = compareFigureFiles(a, b, {});
  EXPECT_TRUE(c.differs);
  EXPECT_FALSE(c.data.has_value());
  EXPECT_EQ(c.problems, (QStringList{QStringLiteral("RMS 46.56 > 3"),
                                     QStringLiteral("no sidecar beside the new figure (the reference has %1)").arg(dir.filePath(QStringLiteral("a.json")))}));
  ASSERT_EQ(c.pages.size(), 1u);
  EXPECT_FALSE(c.pages[0].diffPng.isEmpty());
  EXPECT_EQ(describeComparison(c).first(),
            QStringLiteral("RMS 46.56 > 3; max channel difference 255 of 255; 40 pixels differ (3.33%), in x 0-39, y 10-10"));
  // A tolerance above it passes the pixels; the missing sidecar still differs.
  CompareOptions loose;
  loose.tolerance = 50;
  EXPECT_EQ(compareFigureFiles(a, b, loose).problems.size(), 1);
  // Without kept images, no image is encoded but the diff image.
  loose.keepImages = false;
  const FigureComparison bare = compareFigureFiles(a, b, loose);
  EXPECT_TRUE(bare.pages[0].images.reference.isEmpty());
  EXPECT_FALSE(bare.pages[0].diffPng.isEmpty());
}

TEST(CompareFigureFiles, ABadSidecarIsNamed) {
  const QTemporaryDir dir;
  const QString a = figure(dir, QStringLiteral("a"), filled(4, 3, Qt::white), {1.0, 2.0, 3.0});
  const QString b = figure(dir, QStringLiteral("b"), filled(4, 3, Qt::white), {});
  writeFileIn(dir.filePath(QStringLiteral("b.json")), "[]");
  EXPECT_EQ(testing::messageOf<InputError>([&] { compareFigureFiles(a, b, {}); }),
            dir.filePath(QStringLiteral("b.json")) + QStringLiteral(": not a koopinv figure sidecar (expected a JSON object)"));
}

TEST(RmsText, FourDigitsUnlessTheyWouldCrossTheTolerance) {
  EXPECT_EQ(rmsText(2.954321, 3.0), QStringLiteral("2.954"));
  EXPECT_EQ(rmsText(46.5584, 3.0), QStringLiteral("46.56"));
  // 3.00004 rounds to 3, which is not above 3: the shortest text that is.
  EXPECT_EQ(rmsText(3.00004, 3.0), QStringLiteral("3.00004"));
  EXPECT_EQ(rmsText(2.99996, 3.0), QStringLiteral("3"));
}

}  // namespace
}  // namespace koopinv::reports
