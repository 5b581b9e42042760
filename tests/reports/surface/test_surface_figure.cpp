// SPDX-License-Identifier: GPL-3.0-or-later
// The report's surface figure, written as the report writes it and held against its own layout
// (reports/surface/surface_layout.h): the colour bar, the mesh, the axes and the texts where the
// layout puts them, and nothing anywhere else. Set KOOPINV_SURFACE_EXAMPLE to a file name to
// keep a copy for a person to look at. Part of koopinv_reports_tests (its main() is in
// test_surface_renderer.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include <QFile>
#include <QFontMetricsF>
#include <QImage>
#include <QPainter>
#include <QPen>
#include <QPointF>
#include <QPolygonF>
#include <QRect>
#include <QRectF>
#include <QTemporaryDir>

#include "reports/base/figure_export.h"
#include "reports/base/style.h"
#include "reports/surface/surface_camera.h"
#include "reports/surface/surface_layout.h"
#include "reports/surface/surface_mesh.h"
#include "reports/surface/surface_renderer.h"
#include "tests/reports/surface/surface_examples.h"
#include "tests/reports/surface/surface_pixels.h"

namespace koopinv::reports {
namespace {

using namespace koopinv::testing;

TEST(SurfaceRenderer, WritesExampleFigure) {
  // The report's figure at the report's size, written as the report writes it (saveImagePng)
  // into a temporary folder and read back, then held against its own layout: the colour bar is
  // viridis where the layout put it, the surface lies where the camera projects the mesh, the
  // axes along their edges, every text is drawn in its box, and nothing is drawn anywhere else.
  const SurfaceData d = trackingErrorExample();
  const QSize size = style().pngSize;
  renderSurface(d, size);  // warm-up: the first context creation loads llvmpipe
  const auto start = std::chrono::steady_clock::now();
  const QImage rendered = renderSurface(d, size);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "renderSurface " << size.width() << " x " << size.height() << ": " << seconds * 1e3 << " ms\n";

  const QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = dir.filePath(QStringLiteral("fig-surface.png"));
  saveImagePng(rendered, path);
  if (const QString keep = qEnvironmentVariable("KOOPINV_SURFACE_EXAMPLE"); !keep.isEmpty()) {
    QFile::remove(keep);
    EXPECT_TRUE(QFile::copy(path, keep)) << keep.toStdString();
    std::cout << "example figure: " << keep.toStdString() << "\n";
  }
  const QImage image = QImage(path).convertToFormat(QImage::Format_ARGB32);
  ASSERT_EQ(image.size(), size) << path.toStdString();
  EXPECT_EQ(differingPixels(image, rendered), 0);

  const surface::Mesh mesh = surface::buildMesh(d);
  const surface::Layout layout = surface::layoutFor(d, mesh, size);
  const surface::Camera& camera = layout.camera;
  const surface::Metrics& metrics = layout.metrics;

  // The colour bar: inside its frame, every row is viridis at the row's height, top 1, bottom 0.
  const QRect bar = layout.colourBar;
  long barPixels = 0, offBar = 0;
  for (int y = bar.top() + 2; y <= bar.bottom() - 2; ++y)
    for (int x = bar.left() + 2; x <= bar.right() - 2; ++x, ++barPixels)
      offBar += image.pixel(x, y) != viridis(1.0 - (y - bar.top() + 0.5) / bar.height()).rgb();
  EXPECT_GT(barPixels, 10000);
  EXPECT_EQ(offBar, 0);

  // The surface: where the camera projects the middle of a drawn cell, the pixel is viridis,
  // mostly at the cell's colour coordinate (a few cells hide behind nearer parts of the surface,
  // or are seen edge-on) ...
  long cells = 0, onMap = 0;
  std::vector<double> error;
  for (int i = 0; i + 1 < mesh.ny; ++i)
    for (int j = 0; j + 1 < mesh.nx; ++j) {
      if (!mesh.cellDrawn(i, j)) continue;
      const int k00 = mesh.at(i, j), k11 = mesh.at(i + 1, j + 1);
      const QPointF q = camera.pixel(0.5 * (mesh.p[k00] + mesh.p[k11]));  // on the cell's diagonal
      const ViridisMatch v = matchViridis(image.pixel(static_cast<int>(q.x()), static_cast<int>(q.y())));
      ++cells;
      if (!v.viridis) continue;
      ++onMap;
      error.push_back(std::abs(v.t - 0.5 * (mesh.t[k00] + mesh.t[k11])));
    }
  EXPECT_EQ(cells, 29 * 19);
  EXPECT_GT(onMap, 0.95 * cells);
  EXPECT_LT(quantile(error, 0.5), 0.02);
  // ... and no viridis pixel lies where the camera projects no drawn cell (left of the bar).
  QImage covered(size, QImage::Format_Grayscale8);
  covered.fill(0);
  {
    QPainter painter(&covered);
    painter.setPen(QPen(Qt::white, 5.0));  // and 2.5 pixels around: anti-aliased edges
    painter.setBrush(Qt::white);
    for (int i = 0; i + 1 < mesh.ny; ++i)
      for (int j = 0; j + 1 < mesh.nx; ++j) {
        if (!mesh.cellDrawn(i, j)) continue;
        const auto at = [&](int di, int dj) { return camera.pixel(mesh.p[mesh.at(i + di, j + dj)]); };
        painter.drawPolygon(QPolygonF({at(0, 0), at(0, 1), at(1, 1)}));  // the triangles GL draws
        painter.drawPolygon(QPolygonF({at(0, 0), at(1, 1), at(1, 0)}));
      }
  }
  long strayMesh = 0;
  for (int y = 0; y < size.height(); ++y)
    for (int x = 0; x < bar.left() - 3; ++x)
      strayMesh += qGray(covered.pixel(x, y)) == 0 && matchViridis(image.pixel(x, y)).viridis;
  EXPECT_EQ(strayMesh, 0);

  // The axes: grey ink along the box's three axis edges (drawn over everything else).
  const auto greyInk = [&](QPointF q) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const QRgb p = image.pixel(static_cast<int>(q.x()) + dx, static_cast<int>(q.y()) + dy);
        const int hi = std::max({qRed(p), qGreen(p), qBlue(p)}), lo = std::min({qRed(p), qGreen(p), qBlue(p)});
        if (hi <= 150 && hi - lo <= 12) return true;
      }
    return false;
  };
  for (const surface::Axis& axis : layout.axes)
    for (int k = 1; k < 20; ++k) {
      const QPointF q = camera.pixel(axis.from + (axis.to - axis.from) * (k / 20.0));
      EXPECT_TRUE(greyInk(q)) << "axis " << axis.coordinate << " at " << k << " / 20";
    }

  // The texts: ink (dark pixels) in the box of every tick label, axis title and the title.
  for (const surface::TextItem& t : layout.texts) {
    const QRect box = t.bounds().toAlignedRect() & image.rect();
    EXPECT_GT(darkPixels(image, box), std::max(20.0, 0.03 * box.width() * box.height())) << t.text.toStdString();
  }

  // Nothing else: outside the box (with its tick marks), the texts and the colour bar's band
  // (the bar, its ticks, labels and title), every pixel is background.
  QRectF box;
  for (const Eigen::Vector3d& c : surface::boxCorners()) box = box.united(QRectF(camera.pixel(c), QSizeF(1e-9, 1e-9)));
  const double reach = metrics.tickLength + metrics.axisLine + 2.0;
  std::vector<QRectF> drawn = {box.adjusted(-reach, -reach, reach, reach)};
  for (const surface::TextItem& t : layout.texts) drawn.push_back(t.bounds().adjusted(-2, -2, 2, 2));
  const double label = QFontMetricsF(metrics.tick).height();
  drawn.push_back(QRectF(bar.left() - 3, bar.top() - label, size.width(), bar.height() + 2 * label));
  long stray = 0;
  for (int y = 0; y < size.height(); ++y)
    for (int x = 0; x < size.width(); ++x) {
      const QPointF centre(x + 0.5, y + 0.5);
      if (std::none_of(drawn.begin(), drawn.end(), [&](const QRectF& r) { return r.contains(centre); }))
        stray += !isBackground(image.pixel(x, y));
    }
  EXPECT_EQ(stray, 0);
}

}  // namespace
}  // namespace koopinv::reports
