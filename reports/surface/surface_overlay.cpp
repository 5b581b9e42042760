// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_overlay.h"

#include <algorithm>

#include <QColor>
#include <QPainter>
#include <QPen>
#include <QPointF>
#include <QRect>
#include <QRectF>

#include "reports/base/style.h"

namespace koopinv::reports::surface {
namespace {

void drawText(QPainter& painter, const TextItem& t) {
  painter.save();
  painter.translate(t.centre);
  painter.rotate(t.angleDeg);
  painter.setFont(t.font);
  painter.setPen(t.colour);
  painter.drawText(QRectF(-0.5 * t.size.width(), -0.5 * t.size.height(), t.size.width(), t.size.height()),
                   Qt::AlignCenter, t.text);
  painter.restore();
}

void drawColourBar(QPainter& painter, const Layout& L, const Mesh& mesh, const QString& zLabel) {
  const QRect& bar = L.colourBar;
  const Metrics& m = L.metrics;
  for (int row = 0; row < bar.height(); ++row) {
    const double t = 1.0 - (row + 0.5) / bar.height();
    painter.fillRect(QRect(bar.left(), bar.top() + row, bar.width(), 1), viridis(t));
  }
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setPen(QPen(style().axis, m.thinLine));
  painter.setBrush(Qt::NoBrush);
  const QRectF frame(bar.left(), bar.top(), bar.width(), bar.height());
  painter.drawRect(frame);
  double labelRight = frame.right() + m.tickLength;
  for (const Tick& tick : L.zTicks) {
    const double y = frame.bottom() - (tick.value - mesh.zLo) / (mesh.zHi - mesh.zLo) * frame.height();
    painter.setPen(QPen(style().axis, m.thinLine));
    painter.drawLine(QPointF(frame.right(), y), QPointF(frame.right() + m.tickLength, y));
    TextItem t = textItem(tick.label, m.tick, style().axis);
    t.centre = QPointF(frame.right() + m.tickLength + m.labelGap + 0.5 * t.size.width(), y);
    labelRight = std::max(labelRight, t.centre.x() + 0.5 * t.size.width());
    drawText(painter, t);
  }
  if (!zLabel.isEmpty()) {
    TextItem t = textItem(zLabel, m.label, QColor(0, 0, 0), -90.0);
    t.centre = QPointF(labelRight + 2.0 * m.labelGap + 0.5 * t.size.height(), frame.center().y());
    drawText(painter, t);
  }
}

}  // namespace

void drawOverlay(QImage& image, const Layout& layout, const Mesh& mesh, const QString& zLabel) {
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setRenderHint(QPainter::TextAntialiasing, true);
  for (const TextItem& t : layout.texts) drawText(painter, t);
  drawColourBar(painter, layout, mesh, zLabel);
}

}  // namespace koopinv::reports::surface
