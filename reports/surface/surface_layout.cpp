// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_layout.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <QFontMetricsF>

#include "reports/base/style.h"

namespace koopinv::reports::surface {
namespace {

/// The style's font at `points` scaled with the image, and never below 8 pixels (legible).
QFont pixelFont(double points, double scale, bool bold = false) {
  QFont f = styleFont(points, bold);
  f.setPixelSize(std::max(8, static_cast<int>(std::lround(points * 96.0 / 72.0 * scale))));
  return f;
}

/// Angle of a screen direction, turned so that text along it reads left to right (or upwards).
double readableAngle(QPointF d) {
  double a = std::atan2(d.y(), d.x()) * 180.0 / kPi;
  if (a >= 89.5) a -= 180.0;
  if (a < -90.5) a += 180.0;
  return a;
}

double dot(QPointF a, QPointF b) { return a.x() * b.x() + a.y() * b.y(); }

/// Tick labels and axis titles for the camera's current scale and position. A tick label that
/// would overlap one already placed is left out (its tick mark stays).
std::vector<TextItem> axisTexts(const Layout& layout) {
  const Camera& cam = layout.camera;
  const Metrics& m = layout.metrics;
  std::vector<TextItem> texts;
  std::vector<QRectF> placed;
  for (const Axis& axis : layout.axes) {
    const QPointF u = cam.direction(axis.outward);
    const QPointF a0 = cam.pixel(axis.from), a1 = cam.pixel(axis.to);
    QPointF along = a1 - a0;
    along /= std::max(1e-12, std::hypot(along.x(), along.y()));
    QPointF normal(-along.y(), along.x());
    if (dot(normal, u) < 0.0) normal = -normal;
    double far = m.tickLength;  // how far the tick labels reach from the axis line, along normal
    for (std::size_t k = 0; k < axis.ticks.size(); ++k) {
      const QPointF anchor = cam.pixel(axis.point(axis.boxPositions[k]));
      TextItem t = textItem(axis.ticks[k].label, m.tick, style().axis);
      t.centre = anchor + u * (m.tickLength + m.labelGap + t.halfExtent(u));
      const QRectF r = t.bounds();
      if (std::any_of(placed.begin(), placed.end(), [&](const QRectF& q) { return q.intersects(r); })) continue;
      placed.push_back(r.adjusted(-m.labelGap, -m.labelGap, m.labelGap, m.labelGap));
      far = std::max(far, dot(t.centre - a0, normal) + t.halfExtent(normal));
      texts.push_back(t);
    }
    if (!axis.title.isEmpty()) {
      TextItem t = textItem(axis.title, m.label, QColor(0, 0, 0), readableAngle(along));
      t.centre = 0.5 * (a0 + a1) + normal * (far + 2.0 * m.labelGap + t.halfExtent(normal));
      placed.push_back(t.bounds());
      texts.push_back(t);
    }
  }
  return texts;
}

QRectF unite(QRectF r, const std::vector<TextItem>& texts) {
  for (const TextItem& t : texts) r = r.united(t.bounds());
  return r;
}

}  // namespace

Metrics metricsFor(QSize size) {
  const Style& s = style();
  Metrics m;
  m.scale = std::max(0.5, std::min(double(size.width()) / s.logicalSize.width(),
                                   double(size.height()) / s.logicalSize.height()));
  m.title = pixelFont(s.titleSize, m.scale, true);
  m.label = pixelFont(s.labelSize, m.scale);
  m.tick = pixelFont(s.tickSize, m.scale);
  m.pad = 10.0 * m.scale;
  m.tickLength = 4.0 * m.scale;
  m.labelGap = 3.0 * m.scale;
  m.axisLine = s.thinLine * 1.25 * m.scale;
  m.thinLine = s.thinLine * m.scale;
  m.wireLine = 0.6 * m.scale;
  return m;
}

TextItem textItem(const QString& text, const QFont& font, const QColor& colour, double angleDeg) {
  const QFontMetricsF fm(font);
  return {text, font, colour, QPointF(), angleDeg, QSizeF(fm.horizontalAdvance(text), fm.height())};
}

Layout layoutFor(const SurfaceData& data, const Mesh& mesh, QSize size) {
  Layout L;
  L.metrics = metricsFor(size);
  const Metrics& m = L.metrics;
  Camera& cam = L.camera;
  cam.width = size.width();
  cam.height = size.height();

  // Back panes face away from the viewer; the axes run along the front floor edges, z along the
  // leftmost vertical edge.
  for (int c = 0; c < 3; ++c) L.backSide[c] = cam.toViewer[c] > 0.0 ? -1 : 1;
  const double zFloor = -kBoxHalfHeight;
  const double yFront = -L.backSide[1], xFront = -L.backSide[0];
  const double xs[2] = {-1.0, 1.0};
  double bestLeft = INFINITY, zx = -1.0, zy = -1.0;
  for (const double x : xs)
    for (const double y : xs) {
      const double u = cam.right.dot(Eigen::Vector3d(x, y, 0.0));
      if (u < bestLeft) bestLeft = u, zx = x, zy = y;
    }
  Axis& ax = L.axes[0];
  ax = {Eigen::Vector3d(-1.0, yFront, zFloor), Eigen::Vector3d(1.0, yFront, zFloor), Eigen::Vector3d(0.0, yFront, 0.0), 0, {}, {}, data.xLabel};
  Axis& ay = L.axes[1];
  ay = {Eigen::Vector3d(xFront, -1.0, zFloor), Eigen::Vector3d(xFront, 1.0, zFloor), Eigen::Vector3d(xFront, 0.0, 0.0), 1, {}, {}, data.yLabel};
  Axis& az = L.axes[2];
  az = {Eigen::Vector3d(zx, zy, -kBoxHalfHeight), Eigen::Vector3d(zx, zy, kBoxHalfHeight),
        Eigen::Vector3d(zx, zy, 0.0).normalized(), 2, {}, {}, data.zLabel};

  ax.ticks = linearTicks(data.x.front(), data.x.back(), 5);
  for (const Tick& t : ax.ticks) ax.boxPositions.push_back(mesh.boxXY(t.value, data.x));
  ay.ticks = linearTicks(data.y.front(), data.y.back(), 5);
  for (const Tick& t : ay.ticks) ay.boxPositions.push_back(mesh.boxXY(t.value, data.y));
  az.ticks = data.logZ ? logTicks(mesh.zLo, mesh.zHi) : linearTicks(mesh.zLo, mesh.zHi, 5);
  for (const Tick& t : az.ticks) az.boxPositions.push_back(mesh.boxZ(t.value));
  L.zTicks = az.ticks;

  // Title block on top, colour bar block on the right, the box with its labels in between.
  const double W = size.width(), H = size.height();
  const QFontMetricsF titleFm(m.title), labelFm(m.label), tickFm(m.tick);
  const double titleBlock = data.title.isEmpty() ? 0.0 : titleFm.height() + 0.5 * m.pad;
  double tickWidth = 0.0;
  for (const Tick& t : L.zTicks) tickWidth = std::max(tickWidth, tickFm.horizontalAdvance(t.label));
  const double barWidth = 14.0 * m.scale;
  const double barBlock = barWidth + m.tickLength + m.labelGap + tickWidth +
                          (data.zLabel.isEmpty() ? 0.0 : 2.0 * m.labelGap + labelFm.height());
  const QRectF area(m.pad, m.pad + titleBlock, std::max(1.0, W - 4.0 * m.pad - barBlock),
                    std::max(1.0, H - 2.0 * m.pad - titleBlock));

  double uMin = INFINITY, uMax = -INFINITY, vMin = INFINITY, vMax = -INFINITY;
  for (const Eigen::Vector3d& c : boxCorners()) {
    uMin = std::min(uMin, cam.right.dot(c)), uMax = std::max(uMax, cam.right.dot(c));
    vMin = std::min(vMin, cam.up.dot(c)), vMax = std::max(vMax, cam.up.dot(c));
  }
  const double du = uMax - uMin, dv = vMax - vMin;
  const double minScale = 0.15 * std::min(W / du, H / dv);
  const auto boxRect = [&] { return QRectF(cam.scale * uMin, -cam.scale * vMax, cam.scale * du, cam.scale * dv); };
  cam.cx = cam.cy = 0.0;
  cam.scale = std::max(minScale, 0.8 * std::min(area.width() / du, area.height() / dv));
  for (int iteration = 0; iteration < 6; ++iteration) {
    const QRectF box = boxRect();
    const QRectF all = unite(box, axisTexts(L));
    const double left = box.left() - all.left(), rightOver = all.right() - box.right();
    const double top = box.top() - all.top(), bottom = all.bottom() - box.bottom();
    cam.scale = std::max(minScale, std::min((area.width() - left - rightOver) / du, (area.height() - top - bottom) / dv));
  }
  for (int iteration = 0; iteration < 20; ++iteration) {  // labels move a little with the scale
    const QRectF all = unite(boxRect(), axisTexts(L));
    if ((all.width() <= area.width() && all.height() <= area.height()) || cam.scale <= minScale) break;
    cam.scale = std::max(minScale, cam.scale * 0.98);
  }
  // The box with its labels and the colour bar block, as one group centred horizontally.
  const QRectF all = unite(boxRect(), axisTexts(L));
  const double groupLeft = area.left() + 0.5 * std::max(0.0, area.width() - all.width());
  cam.cx = groupLeft - all.left();
  cam.cy = area.center().y() - all.center().y();
  L.texts = axisTexts(L);

  if (!data.title.isEmpty()) {
    TextItem t = textItem(data.title, m.title, QColor(0, 0, 0));
    t.centre = QPointF(0.5 * W, m.pad + 0.5 * titleFm.height());
    L.texts.push_back(t);
  }
  const int barLeft = static_cast<int>(std::lround(groupLeft + all.width() + 2.0 * m.pad));
  const int barHeight = static_cast<int>(std::lround(0.72 * area.height()));
  const int barTop = static_cast<int>(std::lround(area.center().y() - 0.5 * barHeight));
  L.colourBar = QRect(barLeft, barTop, std::max(1, static_cast<int>(std::lround(barWidth))), std::max(1, barHeight));
  return L;
}

}  // namespace koopinv::reports::surface
