// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Images as the tests compare them.

#include <algorithm>
#include <set>

#include <gtest/gtest.h>
#include <QImage>
#include <QRect>
#include <QString>

namespace koopinv::testing {

/// Pixels that differ; every pixel when the sizes differ.
inline long differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return long(a.width()) * a.height();
  long count = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) count += a.pixel(x, y) != b.pixel(x, y);
  return count;
}

/// The PNG at `path` as RGB32, failing the test when it cannot be read.
inline QImage loadPng(const QString& path) {
  QImage image(path);
  EXPECT_FALSE(image.isNull()) << path.toStdString();
  return image.convertToFormat(QImage::Format_RGB32);
}

/// The fraction of pixels (in `region`, or the whole image) that are not (near) white: ink.
inline double inkFraction(const QImage& image, QRect region = {}) {
  if (region.isNull()) region = image.rect();
  long ink = 0;
  for (int y = region.top(); y <= region.bottom(); ++y)
    for (int x = region.left(); x <= region.right(); ++x) {
      const QRgb p = image.pixel(x, y);
      ink += std::min({qRed(p), qGreen(p), qBlue(p)}) < 230;
    }
  return double(ink) / (double(region.width()) * region.height());
}

/// How many colours the image holds.
inline std::size_t distinctColours(const QImage& image) {
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) colours.insert(image.pixel(x, y) | 0xff000000u);
  return colours.size();
}

}  // namespace koopinv::testing
