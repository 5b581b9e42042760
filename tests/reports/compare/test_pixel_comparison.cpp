// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/pixel_comparison: the pixel metrics against hand computations, and the diff
// image.

#include <cmath>

#include <gtest/gtest.h>

#include "reports/compare/pixel_comparison.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::filled;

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

}  // namespace
}  // namespace koopinv::reports
