// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Images as the tests compare them.

#include <QImage>

namespace koopinv::testing {

/// Pixels that differ; every pixel when the sizes differ.
inline long differingPixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return long(a.width()) * a.height();
  long count = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) count += a.pixel(x, y) != b.pixel(x, y);
  return count;
}

}  // namespace koopinv::testing
