// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/pixel_comparison: the pixel metrics against hand computations, and the diff
// image.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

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

/// The definitions of pixel_comparison.h computed plainly, on both images converted to RGBA8888.
PixelComparison byDefinition(const QImage& reference, const QImage& candidate) {
  const QImage a = reference.convertToFormat(QImage::Format_RGBA8888), b = candidate.convertToFormat(QImage::Format_RGBA8888);
  bool opaque = true;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) opaque = opaque && a.constScanLine(y)[4 * x + 3] == 255 && b.constScanLine(y)[4 * x + 3] == 255;
  const int channels = opaque ? 3 : 4;
  PixelComparison p;
  p.referenceSize = a.size();
  p.newSize = b.size();
  p.sameSize = true;
  double squares = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < channels; ++c) {
        const int d = std::abs(a.constScanLine(y)[4 * x + c] - b.constScanLine(y)[4 * x + c]);
        squares += d * d;
        largest = std::max(largest, d);
      }
      if (largest == 0) continue;
      ++p.differingPixels;
      p.maxDifference = std::max(p.maxDifference, largest);
      p.changedRegion |= QRect(x, y, 1, 1);
    }
  p.rms = std::sqrt(squares / (static_cast<double>(a.width()) * a.height() * channels));
  p.differingFraction = static_cast<double>(p.differingPixels) / (static_cast<double>(a.width()) * a.height());
  return p;
}

/// An image of random pixels (a fixed seed), some rows equal to `like`'s when given.
QImage randomImage(int w, int h, QImage::Format format, std::uint32_t seed, bool translucent, const QImage* like = nullptr) {
  QImage image(w, h, QImage::Format_ARGB32);
  std::uint32_t state = seed;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      const QRgb colour = like && (y % 3 != 0 || (state >> 8) % 5 != 0) ? like->convertToFormat(QImage::Format_ARGB32).pixel(x, y)
                                                                     : (state | (translucent ? 0u : 0xff000000u));
      image.setPixel(x, y, colour);
    }
  return image.convertToFormat(format);
}

TEST(ComparePixels, EveryFormatGivesTheNumbersOfTheDefinition) {
  // 32-bit (A)RGB is read in place, the others converted: the same numbers and diff image.
  const std::vector<QImage::Format> formats = {QImage::Format_RGB32, QImage::Format_ARGB32, QImage::Format_ARGB32_Premultiplied,
                                               QImage::Format_RGBA8888, QImage::Format_RGB888, QImage::Format_Grayscale8};
  for (const bool translucent : {false, true})
    for (const QImage::Format fa : formats)
      for (const QImage::Format fb : formats) {
        const QImage a = randomImage(23, 17, fa, 7, translucent);
        const QImage b = randomImage(23, 17, fb, 11, translucent, &a);
        const PixelComparison got = comparePixels(a, b), want = byDefinition(a, b);
        const std::string what = std::to_string(fa) + " against " + std::to_string(fb) + (translucent ? ", translucent" : "");
        EXPECT_EQ(got.rms, want.rms) << what;
        EXPECT_EQ(got.maxDifference, want.maxDifference) << what;
        EXPECT_EQ(got.differingPixels, want.differingPixels) << what;
        EXPECT_EQ(got.differingFraction, want.differingFraction) << what;
        EXPECT_EQ(got.changedRegion, want.changedRegion) << what;
        // The diff image of the images as given and of their RGBA8888 conversions: one image.
        const QImage diff = differenceImage(a, b), converted = differenceImage(a.convertToFormat(QImage::Format_RGBA8888),
                                                                                b.convertToFormat(QImage::Format_RGBA8888));
        EXPECT_EQ(diff, converted) << what;
        EXPECT_EQ(differenceImage(a, b, got), diff) << what;
      }
}

TEST(ComparePixels, AnImageAgainstItselfOrItsCopyIsIdentical) {
  const QImage a = randomImage(40, 30, QImage::Format_RGB32, 3, false);
  QImage copy = a.copy();
  for (const QImage* other : {&a, static_cast<const QImage*>(&copy)}) {
    const PixelComparison p = comparePixels(a, *other);
    EXPECT_TRUE(p.sameSize);
    EXPECT_EQ(p.rms, 0.0);
    EXPECT_EQ(p.differingPixels, 0);
    EXPECT_TRUE(p.changedRegion.isEmpty());
  }
  // RGB32 ignores the byte of alpha: 0x00 there is opaque black, as in its conversion.
  reinterpret_cast<quint32*>(copy.scanLine(5))[5] &= 0x00ffffffu;
  EXPECT_EQ(comparePixels(a, copy).differingPixels, 0);
  EXPECT_EQ(differenceImage(a, copy), differenceImage(a, a));
  reinterpret_cast<quint32*>(copy.scanLine(6))[6] ^= 0x00010000u;
  EXPECT_EQ(comparePixels(a, copy).differingPixels, 1);
}

}  // namespace
}  // namespace koopinv::reports
