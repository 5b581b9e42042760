// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_camera.h
/// The axis box and the fixed oblique camera of the surface figure (internal to reports/surface).
/// GL-free: the same matrices go to GL (surface_osmesa.cpp) and project the 2D label anchors
/// (surface_layout.cpp).
///
/// Box coordinates: the box is [-1, 1] x [-1, 1] x [-h, h] with h = kBoxHalfHeight (the box
/// aspect 1 : 1 : 0.75); x and y map the grid's coordinates onto [-1, 1], z the display range
/// (surface_mesh.h). The camera looks from azimuth kAzimuthDeg and elevation kElevationDeg:
///   toViewer = (cos e cos a, cos e sin a, sin e),  right = unit(e_z x toViewer),
///   up = toViewer x right,
/// and projects orthographically to image pixels (y down) of the final image, W x H:
///   px = cx + S right . p,  py = cy - S up . p.

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <QPointF>

namespace koopinv::reports::surface {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAzimuthDeg = -60.0;
constexpr double kElevationDeg = 28.0;
constexpr double kBoxHalfHeight = 0.75;  ///< box is [-1, 1] x [-1, 1] x [-h, h]

// Camera: modelview = the view rotation; projection = orthographic, mapping the view plane to
// image pixels px = cx + S u, py = cy - S v (y down) for the final image size W x H. The same
// matrices go to GL and project the label anchors.
struct Camera {
  Eigen::Vector3d right, up, toViewer;
  double scale = 1.0, cx = 0.0, cy = 0.0;  ///< S and the image position of the box centre
  double width = 1.0, height = 1.0;

  Camera() {
    const double a = kAzimuthDeg * kPi / 180.0, e = kElevationDeg * kPi / 180.0;
    toViewer = Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    right = Eigen::Vector3d::UnitZ().cross(toViewer).normalized();
    up = toViewer.cross(right);
  }
  QPointF pixel(const Eigen::Vector3d& p) const { return {cx + scale * right.dot(p), cy - scale * up.dot(p)}; }
  QPointF direction(const Eigen::Vector3d& d) const {  ///< unit screen direction of a 3D direction
    const QPointF v(right.dot(d), -up.dot(d));
    const double length = std::hypot(v.x(), v.y());
    return length > 0.0 ? v / length : QPointF(0.0, 1.0);
  }
  double pixelLength(const Eigen::Vector3d& d) const { return scale * std::hypot(right.dot(d), up.dot(d)); }
  Eigen::Matrix4d modelview() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = right.transpose();
    m.block<1, 3>(1, 0) = up.transpose();
    m.block<1, 3>(2, 0) = toViewer.transpose();
    return m;
  }
  Eigen::Matrix4d projection() const {
    const double depth = 1.05 * std::sqrt(2.0 + kBoxHalfHeight * kBoxHalfHeight);
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = 2.0 * scale / width;
    p(0, 3) = 2.0 * cx / width - 1.0;
    p(1, 1) = 2.0 * scale / height;
    p(1, 3) = 1.0 - 2.0 * cy / height;
    p(2, 2) = -1.0 / depth;  // glOrtho(near = -depth, far = depth)
    p(3, 3) = 1.0;
    return p;
  }
};

/// The eight corners of the box; corner k has x = +1 when bit 0 of k is set, y = +1 for bit 1
/// and z = +h for bit 2 (else -1, -1, -h).
inline std::array<Eigen::Vector3d, 8> boxCorners() {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k)
    c[k] = Eigen::Vector3d(k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? kBoxHalfHeight : -kBoxHalfHeight);
  return c;
}

}  // namespace koopinv::reports::surface
