// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_mesh.h
/// The surface in box coordinates (internal to reports/surface), GL-free: per grid point its
/// position in the box (surface_camera.h), its unit normal and its colour coordinate t, and per
/// grid cell whether it is drawn.
///
/// The display value of a point is log10(z) with logZ, else z; the display range [zLo, zHi] is
/// the range of the finite display values, padded when they are constant to 1e-9 relative (by
/// half a decade with logZ, else by half of |z|, or by 1 when z is 0). Then
///   x, y -> -1 + 2 (v - v_first) / (v_last - v_first),   z -> -h + 2 h (v - zLo) / (zHi - zLo),
///   t = clamp((v - zLo) / (zHi - zLo), 0, 1)   (the colour map's argument).
/// A cell (i, j), between rows i, i + 1 and columns j, j + 1, is drawn when its four corners
/// are finite: a missing point leaves a hole of the (up to four) cells around it. Normals come
/// from central differences, one-sided at the border and next to holes.

#include <vector>

#include <Eigen/Core>

#include "reports/surface/surface_camera.h"
#include "reports/surface/surface_data.h"

namespace koopinv::reports::surface {

struct Mesh {
  int nx = 0, ny = 0;
  double zLo = 0.0, zHi = 1.0;           ///< display range (log10 units with logZ)
  std::vector<Eigen::Vector3d> p;        ///< ny * nx positions, row-major (i = y, j = x)
  std::vector<Eigen::Vector3d> n;        ///< unit normals
  std::vector<double> t;                 ///< normalised display value in [0, 1], the colour map's argument
  std::vector<char> finite;
  std::vector<char> cell;                ///< (ny-1) * (nx-1): drawn
  /// x or y (with its grid coordinates) to the box's [-1, 1].
  static double boxXY(double v, const std::vector<double>& grid) { return -1.0 + 2.0 * (v - grid.front()) / (grid.back() - grid.front()); }
  double boxZ(double v) const { return -kBoxHalfHeight + 2.0 * kBoxHalfHeight * (v - zLo) / (zHi - zLo); }
  int at(int i, int j) const { return i * nx + j; }
  bool cellDrawn(int i, int j) const { return i >= 0 && j >= 0 && i < ny - 1 && j < nx - 1 && cell[i * (nx - 1) + j]; }
};

/// The mesh of valid data (surface_validation.h).
Mesh buildMesh(const SurfaceData& d);

}  // namespace koopinv::reports::surface
