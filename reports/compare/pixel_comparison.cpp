// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/pixel_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace koopinv::reports {
namespace {

/// Whether an image is read in place: 32-bit (A)RGB, one quint32 0xAARRGGBB a pixel (RGB32's
/// alpha is 255 whatever its byte holds, as in its conversion to RGBA8888). Other formats are
/// converted to RGBA8888 first.
bool inPlace(const QImage& image) { return image.format() == QImage::Format_RGB32 || image.format() == QImage::Format_ARGB32; }

/// The images as compared: in place when both allow it, else both converted to RGBA8888.
struct Pair {
  QImage a, b;
  bool native = false;
  bool opaqueA = false, opaqueB = false;  ///< native: the format has no alpha (RGB32)
};

Pair pairOf(const QImage& reference, const QImage& candidate) {
  if (inPlace(reference) && inPlace(candidate))
    return {reference, candidate, true, !reference.hasAlphaChannel(), !candidate.hasAlphaChannel()};
  return {reference.convertToFormat(QImage::Format_RGBA8888), candidate.convertToFormat(QImage::Format_RGBA8888), false, false, false};
}

/// Channel c (0 R, 1 G, 2 B, 3 A) of pixel x of a row.
template <bool native>
inline int channel(const uchar* row, int x, int c, bool opaque) {
  if constexpr (!native) return row[4 * x + c];
  const quint32 v = reinterpret_cast<const quint32*>(row)[x];
  switch (c) {
    case 0: return static_cast<int>((v >> 16) & 0xff);
    case 1: return static_cast<int>((v >> 8) & 0xff);
    case 2: return static_cast<int>(v & 0xff);
    default: return opaque ? 255 : static_cast<int>(v >> 24);
  }
}

/// All four channels of pixel x as one number: equal numbers, equal channels.
template <bool native>
inline quint32 pixelKey(const uchar* row, int x, bool opaque) {
  quint32 v;
  std::memcpy(&v, row + 4 * x, sizeof v);
  if constexpr (native) return opaque ? v | 0xff000000u : v;
  return v;
}

template <bool native>
bool opaqueImage(const QImage& image, bool opaqueFormat) {
  if (native && opaqueFormat) return true;
  const int width = image.width();
  for (int y = 0; y < image.height(); ++y) {
    const uchar* row = image.constScanLine(y);
    for (int x = 0; x < width; ++x)
      if (channel<native>(row, x, 3, false) != 255) return false;
  }
  return true;
}

/// Whether rows y of both images hold the same bytes: then every channel agrees (the images are
/// of one format).
bool sameRow(const Pair& p, int y) {
  return p.a.format() == p.b.format() &&
         std::memcmp(p.a.constScanLine(y), p.b.constScanLine(y), static_cast<std::size_t>(p.a.width()) * 4) == 0;
}

template <bool native>
void compared(const Pair& p, PixelComparison& result) {
  const int width = p.a.width(), height = p.a.height();
  const int channels = opaqueImage<native>(p.a, p.opaqueA) && opaqueImage<native>(p.b, p.opaqueB) ? 3 : 4;
  std::uint64_t squares = 0;
  int left = width, top = height, right = -1, bottom = -1;
  for (int y = 0; y < height; ++y) {
    if (sameRow(p, y)) continue;
    const uchar* rowA = p.a.constScanLine(y);
    const uchar* rowB = p.b.constScanLine(y);
    for (int x = 0; x < width; ++x) {
      if (pixelKey<native>(rowA, x, p.opaqueA) == pixelKey<native>(rowB, x, p.opaqueB)) continue;
      int largest = 0;
      for (int c = 0; c < channels; ++c) {
        const int d = std::abs(channel<native>(rowA, x, c, p.opaqueA) - channel<native>(rowB, x, c, p.opaqueB));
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
  const double values = static_cast<double>(width) * height * channels;
  result.rms = values > 0 ? std::sqrt(static_cast<double>(squares) / values) : 0.0;
  const double pixels = static_cast<double>(width) * height;
  result.differingFraction = pixels > 0 ? static_cast<double>(result.differingPixels) / pixels : 0.0;
  if (result.differingPixels > 0) result.changedRegion = QRect(QPoint(left, top), QPoint(right, bottom));
}

template <bool native>
void drawDifference(const Pair& p, const PixelComparison& pixels, QImage& diff) {
  const int width = p.b.width(), height = p.b.height();
  // The region that changed, framed a few pixels outside so the frame hides no change.
  // Its width follows the image's, so that it stays visible when a page shows the image small.
  const int frameWidth = std::max(3, width / 200), margin = 2 * frameWidth;
  const bool framed = !pixels.changedRegion.isEmpty();
  const QRect frame = framed ? pixels.changedRegion.adjusted(-margin, -margin, margin, margin) : QRect();
  const QRect inner = frame.adjusted(frameWidth, frameWidth, -frameWidth, -frameWidth);
  for (int y = 0; y < height; ++y) {
    const uchar* rowA = p.a.constScanLine(y);
    const uchar* rowB = p.b.constScanLine(y);
    const bool same = sameRow(p, y);
    // The frame on this row: the pixels of `frame` that are not in `inner` (both valid when
    // framed, so that QRect::contains is these comparisons).
    const bool frameRow = framed && y >= frame.top() && y <= frame.bottom();
    const bool innerRow = frameRow && y >= inner.top() && y <= inner.bottom();
    auto* out = reinterpret_cast<QRgb*>(diff.scanLine(y));
    for (int x = 0; x < width; ++x) {
      int largest = 0;
      if (!same && pixelKey<native>(rowA, x, p.opaqueA) != pixelKey<native>(rowB, x, p.opaqueB))
        for (int c = 0; c < 4; ++c)
          largest = std::max(largest, std::abs(channel<native>(rowA, x, c, p.opaqueA) - channel<native>(rowB, x, c, p.opaqueB)));
      if (largest >= kStrongDifference) {
        out[x] = kDiffStrong;
      } else if (largest > 0) {
        out[x] = kDiffWeak;
      } else if (frameRow && x >= frame.left() && x <= frame.right() && !(innerRow && x >= inner.left() && x <= inner.right())) {
        out[x] = kDiffFrame;
      } else {
        // Grey, faded towards white: the figure stays readable behind the changes.
        const int grey = qGray(channel<native>(rowB, x, 0, p.opaqueB), channel<native>(rowB, x, 1, p.opaqueB),
                               channel<native>(rowB, x, 2, p.opaqueB));
        const int faded = 255 - (255 - grey) * 3 / 10;
        out[x] = qRgb(faded, faded, faded);
      }
    }
  }
}

}  // namespace

PixelComparison comparePixels(const QImage& reference, const QImage& candidate) {
  PixelComparison result;
  result.referenceSize = reference.size();
  result.newSize = candidate.size();
  result.sameSize = reference.size() == candidate.size();
  if (!result.sameSize) return result;
  // One image against itself (shared pixels): nothing differs.
  if (reference.constBits() == candidate.constBits() && reference.format() == candidate.format()) return result;
  const Pair p = pairOf(reference, candidate);
  if (p.native) {
    compared<true>(p, result);
  } else {
    compared<false>(p, result);
  }
  return result;
}

QImage differenceImage(const QImage& reference, const QImage& candidate) {
  if (reference.size() != candidate.size()) throw std::invalid_argument("differenceImage: the images differ in size");
  return differenceImage(reference, candidate, comparePixels(reference, candidate));
}

QImage differenceImage(const QImage& reference, const QImage& candidate, const PixelComparison& pixels) {
  if (reference.size() != candidate.size()) throw std::invalid_argument("differenceImage: the images differ in size");
  const Pair p = pairOf(reference, candidate);
  QImage diff(p.b.size(), QImage::Format_RGB32);
  if (p.native) {
    drawDifference<true>(p, pixels, diff);
  } else {
    drawDifference<false>(p, pixels, diff);
  }
  return diff;
}

}  // namespace koopinv::reports
