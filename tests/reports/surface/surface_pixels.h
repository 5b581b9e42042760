// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Reading the surface renderer's pixels back, for the tests of reports/surface: viridis
/// recognised by its chromaticity (its colour coordinate and light factor), the colour bar and
/// the mesh found by it, text as dark pixels, the background, and differing pixels.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <vector>

#include <QColor>
#include <QImage>
#include <QRect>

#include "reports/base/style.h"

namespace koopinv::testing {

/// How many pixels of two images of one size differ.
inline long differingPixels(const QImage& a, const QImage& b) {
  long count = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) count += a.pixel(x, y) != b.pixel(x, y);
  return count;
}

// Reading viridis back. The renderer has no specular light, so a mesh pixel is viridis(t) times
// a light factor (and grid lines blend it with black, which keeps the ratio r : g : b): its
// chromaticity r : g : b / (r + g + b) identifies t, and its brightness the light factor.
struct ViridisMatch {
  bool viridis = false;
  double t = 0.0;
  double light = 0.0;  ///< (r + g + b) of the pixel over that of viridis(t)
};

struct ViridisTable {
  static constexpr int n = 1024;
  std::array<std::array<double, 3>, n> chroma;
  std::array<double, n> sum;
  ViridisTable() {
    for (int k = 0; k < n; ++k) {
      const QColor c = reports::viridis(double(k) / (n - 1));
      const double s = c.red() + c.green() + c.blue();
      chroma[k] = {c.red() / s, c.green() / s, c.blue() / s};
      sum[k] = s;
    }
  }
};

inline ViridisMatch matchViridisUncached(QRgb p) {
  static const ViridisTable table;
  const double s = qRed(p) + qGreen(p) + qBlue(p);
  if (s < 40.0) return {};  // too dark to tell
  const double c[3] = {qRed(p) / s, qGreen(p) / s, qBlue(p) / s};
  double best = INFINITY;
  int k = 0;
  for (int i = 0; i < ViridisTable::n; ++i) {
    const double d = std::hypot(c[0] - table.chroma[i][0], c[1] - table.chroma[i][1], c[2] - table.chroma[i][2]);
    if (d < best) best = d, k = i;
  }
  if (best > 0.03) return {};
  return {true, double(k) / (ViridisTable::n - 1), s / table.sum[k]};
}

inline ViridisMatch matchViridis(QRgb p) {
  static std::unordered_map<QRgb, ViridisMatch> cache;
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = cache.find(p);
  if (it != cache.end()) return it->second;
  return cache[p] = matchViridisUncached(p);
}

struct MeshPixels {
  long count = 0;
  std::vector<double> light;
  std::vector<double> t;
  std::vector<int> row;
};

/// The colour bar: the rightmost block of columns that are viridis-like over a third of the
/// image's height. Null when there is none.
inline QRect colourBar(const QImage& image) {
  const auto barColumn = [&](int x) {
    int count = 0;
    for (int y = 0; y < image.height(); ++y) count += matchViridis(image.pixel(x, y)).viridis;
    return count > image.height() / 3;
  };
  int right = image.width() - 1;
  while (right >= 0 && !barColumn(right)) --right;
  if (right < 0) return {};
  int left = right;
  while (left > 0 && barColumn(left - 1)) --left;
  return QRect(left, 0, right - left + 1, image.height());
}

/// The viridis-like pixels of the region (by default everything left of the colour bar).
inline MeshPixels meshPixels(const QImage& image, QRect region = {}) {
  if (region.isNull()) {
    const QRect bar = colourBar(image);
    region = QRect(0, 0, bar.isNull() ? image.width() : bar.left(), image.height());
  }
  MeshPixels m;
  for (int y = region.top(); y <= region.bottom(); ++y)
    for (int x = region.left(); x <= region.right(); ++x) {
      const ViridisMatch v = matchViridis(image.pixel(x, y));
      if (!v.viridis) continue;
      ++m.count;
      m.light.push_back(v.light);
      m.t.push_back(v.t);
      m.row.push_back(y);
    }
  return m;
}

/// The q-quantile of `v` (the element at q (n - 1) of the sorted values); NaN when empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

/// The renderer's background: white.
inline bool isBackground(QRgb p) { return qRed(p) == 255 && qGreen(p) == 255 && qBlue(p) == 255; }

/// Pixels of `region` darker than 120 in every channel: text (and axis lines).
inline long darkPixels(const QImage& image, QRect region) {
  long count = 0;
  for (int y = region.top(); y <= region.bottom(); ++y)
    for (int x = region.left(); x <= region.right(); ++x) {
      const QRgb p = image.pixel(x, y);
      count += qRed(p) < 120 && qGreen(p) < 120 && qBlue(p) < 120;
    }
  return count;
}

}  // namespace koopinv::testing
