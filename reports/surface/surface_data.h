// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_data.h
/// What the surface figure draws, and how it fails (surface_renderer.h holds the data
/// convention and renderSurface). Shared by every step of the renderer.

#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <QString>

namespace koopinv::reports {

/// A surface z(x, y) on a rectangular grid; see the data convention above.
struct SurfaceData {
  std::vector<double> x, y;        ///< grid coordinates, strictly increasing (e.g. N and dt)
  Eigen::MatrixXd z;               ///< y.size() x x.size(); non-finite = missing point (a hole)
  QString xLabel, yLabel, zLabel;  ///< axis titles, e.g. "N", "dt (s)", "max |y - y_d|"
  bool logZ = true;                ///< colour and height by log10(z)
  QString title;                   ///< drawn above the figure; empty for none
};

/// OSMesa or GL failed, or the image came out blank.
class RenderError : public std::runtime_error {
 public:
  using runtime_error::runtime_error;
};

/// Largest accepted width or height of the image, in pixels.
inline constexpr int kMaxSurfaceImageSide = 8192;

}  // namespace koopinv::reports
