// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file pixel_comparison.h
/// Two images compared pixel by pixel, and the diff image that shows where they differ.
///
/// Both images are read as 8-bit RGBA, not premultiplied. With n = W x H pixels, C channels and
/// a_pc, b_pc the 0-255 values of channel c of pixel p in the reference and in the new image:
///
///     RMS = sqrt( (1 / (n C)) sum_p sum_c (a_pc - b_pc)^2 )
///
/// C = 3 (R, G, B) when both images are fully opaque, as every koopinv figure is, else C = 4
/// (R, G, B, A). This is matplotlib's calculate_rms (matplotlib.testing.compare, which
/// pytest-mpl uses): the root mean square over every channel value of the images, with alpha
/// dropped from opaque images. A pair is within tolerance when RMS <= tolerance
/// (figure_comparison.h: kDefaultTolerance). Beside it: the maximum channel difference
/// max |a_pc - b_pc| (0-255), the differing pixels (any channel differs) and their fraction of
/// n, and the bounding box of the differing pixels. Images of different sizes are not compared:
/// a difference, with no RMS.

#include <QImage>
#include <QRect>
#include <QSize>

namespace koopinv::reports {

struct PixelComparison {
  QSize referenceSize, newSize;
  bool sameSize = false;
  double rms = 0.0;                ///< as defined above; 0 when the sizes differ (not compared)
  int maxDifference = 0;           ///< largest |a_pc - b_pc|, 0-255
  qint64 differingPixels = 0;      ///< pixels in which any channel differs
  double differingFraction = 0.0;  ///< differingPixels / n
  QRect changedRegion;             ///< bounding box of the differing pixels; empty when none
};

/// Compares two images by the definitions above.
PixelComparison comparePixels(const QImage& reference, const QImage& candidate);

/// The diff image: `candidate` greyed out and faded, the pixels that differ from `reference`
/// in a strong colour (kDiffStrong when some channel differs by at least kStrongDifference,
/// kDiffWeak for smaller differences: antialiasing, edges), and a frame (kDiffFrame) around
/// the region that changed. Requires images of the same size.
QImage differenceImage(const QImage& reference, const QImage& candidate);
/// The same, for images already compared: `pixels` is comparePixels(reference, candidate).
QImage differenceImage(const QImage& reference, const QImage& candidate, const PixelComparison& pixels);
inline constexpr int kStrongDifference = 64;
inline constexpr QRgb kDiffStrong = 0xffd7001e;  ///< red
inline constexpr QRgb kDiffWeak = 0xffff9900;    ///< orange
inline constexpr QRgb kDiffFrame = 0xff0059ff;   ///< blue

}  // namespace koopinv::reports
