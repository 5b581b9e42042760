// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/pixel_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

namespace koopinv::reports {
namespace {

QImage rgba(const QImage& image) { return image.convertToFormat(QImage::Format_RGBA8888); }

bool opaque(const QImage& image) {
  if (!image.hasAlphaChannel()) return true;
  for (int y = 0; y < image.height(); ++y) {
    const uchar* row = image.constScanLine(y);
    for (int x = 0; x < image.width(); ++x)
      if (row[4 * x + 3] != 255) return false;
  }
  return true;
}

}  // namespace

PixelComparison comparePixels(const QImage& reference, const QImage& candidate) {
  PixelComparison result;
  result.referenceSize = reference.size();
  result.newSize = candidate.size();
  result.sameSize = reference.size() == candidate.size();
  if (!result.sameSize) return result;
  const QImage a = rgba(reference), b = rgba(candidate);
  const int channels = opaque(a) && opaque(b) ? 3 : 4;
  std::uint64_t squares = 0;
  int left = a.width(), top = a.height(), right = -1, bottom = -1;
  for (int y = 0; y < a.height(); ++y) {
    const uchar* p = a.constScanLine(y);
    const uchar* q = b.constScanLine(y);
    for (int x = 0; x < a.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < channels; ++c) {
        const int d = std::abs(int(p[4 * x + c]) - int(q[4 * x + c]));
        squares += static_cast<std::uint64_t>(d * d);
        largest = std::max(largest, d);
      }
      if (largest == 0) continue;
      ++result.differingPixels;
      result.maxDifference = std::max(result.maxDifference, largest);
      left = std::min(left, x);
      right = std::max(right, x);
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  }
  const double values = static_cast<double>(a.width()) * a.height() * channels;
  result.rms = values > 0 ? std::sqrt(static_cast<double>(squares) / values) : 0.0;
  const double pixels = static_cast<double>(a.width()) * a.height();
  result.differingFraction = pixels > 0 ? static_cast<double>(result.differingPixels) / pixels : 0.0;
  if (result.differingPixels > 0) result.changedRegion = QRect(QPoint(left, top), QPoint(right, bottom));
  return result;
}

QImage differenceImage(const QImage& reference, const QImage& candidate) {
  if (reference.size() != candidate.size()) throw std::invalid_argument("differenceImage: the images differ in size");
  const QImage a = rgba(reference), b = rgba(candidate);
  QImage diff(b.size(), QImage::Format_RGB32);
  const PixelComparison pixels = comparePixels(a, b);
  // The region that changed, framed a few pixels outside so the frame hides no change.
  // Its width follows the image's, so that it stays visible when a page shows the image small.
  const int width = std::max(3, b.width() / 200), margin = 2 * width;
  const QRect frame = pixels.changedRegion.isEmpty() ? QRect() : pixels.changedRegion.adjusted(-margin, -margin, margin, margin);
  const QRect inner = frame.adjusted(width, width, -width, -width);
  for (int y = 0; y < b.height(); ++y) {
    const uchar* p = a.constScanLine(y);
    const uchar* q = b.constScanLine(y);
    auto* out = reinterpret_cast<QRgb*>(diff.scanLine(y));
    for (int x = 0; x < b.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(int(p[4 * x + c]) - int(q[4 * x + c])));
      if (largest >= kStrongDifference) {
        out[x] = kDiffStrong;
      } else if (largest > 0) {
        out[x] = kDiffWeak;
      } else if (frame.contains(x, y) && !inner.contains(x, y)) {
        out[x] = kDiffFrame;
      } else {
        // Grey, faded towards white: the figure stays readable behind the changes.
        const int grey = qGray(q[4 * x], q[4 * x + 1], q[4 * x + 2]);
        const int faded = 255 - (255 - grey) * 3 / 10;
        out[x] = qRgb(faded, faded, faded);
      }
    }
  }
  return diff;
}

}  // namespace koopinv::reports
