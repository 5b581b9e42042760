// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_layout.h
/// Where everything of the surface figure goes in the final image (internal to reports/surface),
/// GL-free: the sizes (fonts, gaps, line widths) scaled with the image, the three axes with
/// their ticks, the camera's scale and position, the 2D text items (tick labels, axis titles,
/// title) at the projections of their 3D anchors, and the colour bar's rectangle.
///
/// The page: the title block on top, the colour bar block on the right, and the box with its
/// labels in between, scaled to fit and centred as one group with the colour bar. The axes run
/// along the front floor edges (x and y) and the leftmost vertical edge (z); the back panes
/// face away from the viewer. All sizes are in final image pixels. Text sizes come from the
/// fonts (QFontMetricsF), so a QGuiApplication must exist and the style's fonts be registered.

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRect>
#include <QRectF>
#include <QSize>
#include <QSizeF>
#include <QString>

#include "reports/surface/surface_camera.h"
#include "reports/surface/surface_mesh.h"
#include "reports/surface/surface_data.h"
#include "reports/surface/surface_ticks.h"

namespace koopinv::reports::surface {

/// Fonts and sizes, in final image pixels.
struct Metrics {
  double scale;  ///< image size over the style's logical figure size
  QFont title, label, tick;
  double pad, tickLength, labelGap, axisLine, thinLine, wireLine;
};

/// The sizes for an image of `size`: the style's sizes times the image's size over the style's
/// logical figure size (at least 0.5).
Metrics metricsFor(QSize size);

/// A text drawn centred at `centre`, turned by angleDeg (clockwise on the screen, as QPainter
/// turns); `size` is its unturned box.
struct TextItem {
  QString text;
  QFont font;
  QColor colour;
  QPointF centre;
  double angleDeg = 0.0;
  QSizeF size;
  QRectF bounds() const {  ///< axis-aligned bounds of the rotated text box
    const double a = angleDeg * kPi / 180.0;
    const double hx = 0.5 * (std::abs(std::cos(a)) * size.width() + std::abs(std::sin(a)) * size.height());
    const double hy = 0.5 * (std::abs(std::sin(a)) * size.width() + std::abs(std::cos(a)) * size.height());
    return {centre.x() - hx, centre.y() - hy, 2.0 * hx, 2.0 * hy};
  }
  double halfExtent(QPointF u) const {  ///< half of the text box's extent along the unit vector u
    const double a = angleDeg * kPi / 180.0;
    return 0.5 * (std::abs(u.x() * std::cos(a) + u.y() * std::sin(a)) * size.width() +
                  std::abs(-u.x() * std::sin(a) + u.y() * std::cos(a)) * size.height());
  }
};

/// `text` in `font`, sized by its font metrics, not yet placed.
TextItem textItem(const QString& text, const QFont& font, const QColor& colour, double angleDeg = 0.0);

/// One axis of the box: an edge, the outward direction of its tick labels, and its ticks.
struct Axis {
  Eigen::Vector3d from, to;  ///< the edge, box coordinates
  Eigen::Vector3d outward;   ///< unit, 3D direction of the tick marks and labels
  int coordinate;            ///< 0 x, 1 y, 2 z
  std::vector<Tick> ticks;
  std::vector<double> boxPositions;  ///< the ticks along the edge's coordinate
  QString title;
  Eigen::Vector3d point(double boxValue) const {
    Eigen::Vector3d p = from;
    p[coordinate] = boxValue;
    return p;
  }
};

/// Everything placed: what GL draws (camera, axes, back panes) and what QPainter draws after it
/// (texts, colour bar).
struct Layout {
  Camera camera;
  Metrics metrics;
  std::array<Axis, 3> axes;
  std::array<int, 3> backSide;  ///< per coordinate: -1 or +1, the side of the back pane
  std::vector<TextItem> texts;  ///< the axes' tick labels and titles, then the title
  QRect colourBar;
  std::vector<Tick> zTicks;     ///< the z axis's ticks, also the colour bar's
};

/// The layout of valid data (surface_validation.h) and its mesh in an image of `size`.
Layout layoutFor(const SurfaceData& data, const Mesh& mesh, QSize size);

}  // namespace koopinv::reports::surface
