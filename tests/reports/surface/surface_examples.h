// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Surfaces shared by the tests of reports/surface.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "reports/surface/surface_renderer.h"

namespace koopinv::testing {

/// The report's figure: err(N, dt) = max(1e-6, exp(-N dt) (1 + dt)) over N = 2, 4, ..., 60 and
/// dt = 0.05, 0.1, ..., 1, titled and labelled as in the report.
inline reports::SurfaceData trackingErrorExample() {
  reports::SurfaceData d;
  for (int N = 2; N <= 60; N += 2) d.x.push_back(N);
  for (int k = 1; k <= 20; ++k) d.y.push_back(0.05 * k);
  d.z.resize(static_cast<Eigen::Index>(d.y.size()), static_cast<Eigen::Index>(d.x.size()));
  for (std::size_t i = 0; i < d.y.size(); ++i)
    for (std::size_t j = 0; j < d.x.size(); ++j)
      d.z(i, j) = std::max(1e-6, std::exp(-d.x[j] * d.y[i]) * (1.0 + d.y[i]));
  d.xLabel = "N";
  d.yLabel = "dt (s)";
  d.zLabel = "max |y - y_d|";
  d.title = "Tracking error over N and dt";
  return d;
}

}  // namespace koopinv::testing

