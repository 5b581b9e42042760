// SPDX-License-Identifier: GPL-3.0-or-later
// The camera and the layout of the surface figure (reports/surface/surface_camera.h,
// surface_layout.h), without GL: the camera's orientation as surface_renderer.h describes it,
// its GL matrices against its pixel projection, and the layout's promises (axes on the box's
// outline with their labels outside it, labels that do not overlap, everything inside the
// image, the colour bar right of the box, the title on top, fonts scaled with the image), on
// the report's figure at several sizes.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <QPointF>
#include <QRectF>
#include <QStringList>

#include "reports/base/style.h"
#include "reports/surface/surface_camera.h"
#include "reports/surface/surface_layout.h"
#include "reports/surface/surface_mesh.h"
#include "tests/reports/surface/surface_examples.h"

namespace koopinv::reports::surface {
namespace {

using koopinv::testing::trackingErrorExample;

const std::vector<QSize> kSizes = {QSize(1600, 1000), QSize(800, 500), QSize(640, 640), QSize(400, 250)};

double dot(QPointF a, QPointF b) { return a.x() * b.x() + a.y() * b.y(); }

// ---------------------------------------------------------------------------------------------
// Camera.
TEST(SurfaceCamera, LooksFromTheDocumentedDirection) {
  const Camera cam;
  EXPECT_NEAR(std::asin(cam.toViewer.z()) * 180.0 / kPi, 28.0, 1e-12);  // elevation
  EXPECT_NEAR(std::atan2(cam.toViewer.y(), cam.toViewer.x()) * 180.0 / kPi, -60.0, 1e-12);  // azimuth
  // A right-handed orthonormal frame with the screen's up in the vertical plane of e_z.
  EXPECT_NEAR(cam.right.norm(), 1.0, 1e-15);
  EXPECT_NEAR(cam.up.norm(), 1.0, 1e-15);
  EXPECT_NEAR(cam.toViewer.norm(), 1.0, 1e-15);
  EXPECT_NEAR(cam.right.dot(cam.up), 0.0, 1e-15);
  EXPECT_NEAR((cam.right.cross(cam.up) - cam.toViewer).norm(), 0.0, 1e-15);
  EXPECT_NEAR(cam.right.z(), 0.0, 1e-15);
  EXPECT_GT(cam.up.z(), 0.0);

  // As surface_renderer.h says: x grows towards the lower right, y towards the upper right, z
  // up (image y points down).
  const QPointF x = cam.pixel(Eigen::Vector3d::UnitX()) - cam.pixel(Eigen::Vector3d::Zero());
  const QPointF y = cam.pixel(Eigen::Vector3d::UnitY()) - cam.pixel(Eigen::Vector3d::Zero());
  const QPointF z = cam.pixel(Eigen::Vector3d::UnitZ()) - cam.pixel(Eigen::Vector3d::Zero());
  EXPECT_GT(x.x(), 0.0);
  EXPECT_GT(x.y(), 0.0);
  EXPECT_GT(y.x(), 0.0);
  EXPECT_LT(y.y(), 0.0);
  EXPECT_NEAR(z.x(), 0.0, 1e-15);
  EXPECT_LT(z.y(), 0.0);
}

TEST(SurfaceCamera, GlMatricesProjectAsThePixelsDo) {
  // GL draws with projection * modelview, the labels are placed with pixel(): they must agree,
  // viewport pixel (ndc_x + 1) / 2 W, (1 - ndc_y) / 2 H (image rows downwards), and nothing of
  // the box may fall outside the depth range.
  Camera cam;
  cam.width = 900.0;
  cam.height = 560.0;
  cam.scale = 187.25;
  cam.cx = 431.5;
  cam.cy = 297.75;
  const Eigen::Matrix4d glMatrix = cam.projection() * cam.modelview();
  const std::array<Eigen::Vector3d, 8> corners = boxCorners();
  std::vector<Eigen::Vector3d> points(corners.begin(), corners.end());
  points.push_back(Eigen::Vector3d(0.3, -0.7, 0.2));
  points.push_back(Eigen::Vector3d::Zero());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector4d q = glMatrix * p.homogeneous();
    EXPECT_DOUBLE_EQ(q.w(), 1.0);  // orthographic
    const QPointF gl((q.x() + 1.0) / 2.0 * cam.width, (1.0 - q.y()) / 2.0 * cam.height);
    const QPointF pixel = cam.pixel(p);
    EXPECT_NEAR(gl.x(), pixel.x(), 1e-9);
    EXPECT_NEAR(gl.y(), pixel.y(), 1e-9);
    EXPECT_GT(q.z(), -1.0);
    EXPECT_LT(q.z(), 1.0);
  }
  // Nearer the viewer is smaller depth (GL_LEQUAL keeps the nearest).
  const Eigen::Vector4d near = glMatrix * (0.5 * cam.toViewer).homogeneous();
  const Eigen::Vector4d far = glMatrix * (-0.5 * cam.toViewer).homogeneous();
  EXPECT_LT(near.z(), far.z());

  // Lengths and directions on the screen of 3D directions.
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.6, 0.0, 0.8)}) {
    const QPointF step = cam.pixel(points[8] + d) - cam.pixel(points[8]);
    EXPECT_NEAR(cam.pixelLength(d), std::hypot(step.x(), step.y()), 1e-9);
    const QPointF u = cam.direction(d);
    EXPECT_NEAR(u.x(), step.x() / std::hypot(step.x(), step.y()), 1e-12);
    EXPECT_NEAR(u.y(), step.y() / std::hypot(step.x(), step.y()), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Layout.
Layout reportLayout(QSize size) {
  const SurfaceData d = trackingErrorExample();
  return layoutFor(d, buildMesh(d), size);
}

/// The labels of `ticks`, joined by ", ".
std::string text(const std::vector<Tick>& ticks) {
  QStringList l;
  for (const Tick& t : ticks) l << t.label;
  return l.join(", ").toStdString();
}

bool isTickLabel(const Layout& L, const TextItem& t) { return t.font == L.metrics.tick && t.colour == style().axis; }

/// The corners of a text's turned box, as QPainter turns it (clockwise on the screen).
std::array<QPointF, 4> turnedBox(const TextItem& t) {
  const double a = t.angleDeg * kPi / 180.0, c = std::cos(a), s = std::sin(a);
  const double w = 0.5 * t.size.width(), h = 0.5 * t.size.height();
  std::array<QPointF, 4> corners;
  int k = 0;
  for (const auto& [x, y] : {std::pair{-w, -h}, std::pair{w, -h}, std::pair{w, h}, std::pair{-w, h}})
    corners[k++] = t.centre + QPointF(x * c - y * s, x * s + y * c);
  return corners;
}

/// Whether the turned boxes of two texts overlap (no separating axis among their edges').
bool overlap(const TextItem& a, const TextItem& b) {
  const std::array<QPointF, 4> p = turnedBox(a), q = turnedBox(b);
  for (const std::array<QPointF, 4>* box : {&p, &q})
    for (int k = 0; k < 2; ++k) {
      const QPointF edge = (*box)[k + 1] - (*box)[k], axis(-edge.y(), edge.x());
      double pLo = INFINITY, pHi = -INFINITY, qLo = INFINITY, qHi = -INFINITY;
      for (const QPointF& c : p) pLo = std::min(pLo, dot(c, axis)), pHi = std::max(pHi, dot(c, axis));
      for (const QPointF& c : q) qLo = std::min(qLo, dot(c, axis)), qHi = std::max(qHi, dot(c, axis));
      if (pHi <= qLo || qHi <= pLo) return false;
    }
  return true;
}

TEST(SurfaceLayout, ReportFigureHasItsTicks) {
  const Layout L = reportLayout(style().pngSize);
  EXPECT_EQ(text(L.axes[0].ticks), "10, 20, 30, 40, 50, 60");
  EXPECT_EQ(text(L.axes[1].ticks), "0.2, 0.4, 0.6, 0.8, 1.0");
  EXPECT_EQ(text(L.axes[2].ticks), "1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1");
  EXPECT_EQ(text(L.zTicks), text(L.axes[2].ticks));
  EXPECT_EQ(L.axes[0].title, "N");
  EXPECT_EQ(L.axes[1].title, "dt (s)");
  EXPECT_EQ(L.axes[2].title, "max |y - y_d|");
  // Tick positions on the box: x = 10 of 2 .. 60 is -1 + 2 * 8 / 58; z = 1e-6 is the floor.
  EXPECT_NEAR(L.axes[0].boxPositions.front(), -1.0 + 2.0 * 8.0 / 58.0, 1e-15);
  EXPECT_NEAR(L.axes[2].boxPositions.front(), -kBoxHalfHeight, 1e-15);
}

TEST(SurfaceLayout, FontsScaleWithTheImage) {
  // Pixel sizes: the style's points (9.5 tick, 11 label, 13 title) at 96 dpi times the image's
  // scale over the logical 800 x 500, rounded: 9.5 * 4 / 3 = 12.67 -> 13, at twice that 25.
  const Style& s = style();
  const Metrics logical = metricsFor(s.logicalSize), png = metricsFor(s.pngSize);
  EXPECT_EQ(logical.scale, 1.0);
  EXPECT_EQ(png.scale, 2.0);
  EXPECT_EQ(logical.tick.pixelSize(), 13);
  EXPECT_EQ(png.tick.pixelSize(), 25);
  EXPECT_EQ(png.label.pixelSize(), 29);
  EXPECT_EQ(png.title.pixelSize(), 35);
  EXPECT_TRUE(png.title.bold());
  EXPECT_FALSE(png.tick.bold());
  EXPECT_EQ(png.title.family(), s.family);
  EXPECT_DOUBLE_EQ(png.tickLength, 2.0 * logical.tickLength);
  // The smaller side ratio counts, never below 0.5, and text never below 8 pixels.
  EXPECT_EQ(metricsFor(QSize(1600, 500)).scale, 1.0);
  const Metrics tiny = metricsFor(QSize(60, 40));
  EXPECT_EQ(tiny.scale, 0.5);
  EXPECT_EQ(tiny.tick.pixelSize(), 8);
}

TEST(SurfaceLayout, AxesRunAlongTheOutlineWithLabelsOutside) {
  for (const QSize size : kSizes) {
    SCOPED_TRACE(std::to_string(size.width()) + " x " + std::to_string(size.height()));
    const Layout L = reportLayout(size);
    const Camera& cam = L.camera;
    // The back panes face away from the viewer.
    for (int c = 0; c < 3; ++c) EXPECT_LT(L.backSide[c] * cam.toViewer[c], 0.0) << c;
    // x and y on the floor's front edges, z on the leftmost vertical edge.
    EXPECT_EQ(L.axes[0].from.y(), -L.backSide[1]);
    EXPECT_EQ(L.axes[1].from.x(), -L.backSide[0]);
    EXPECT_EQ(L.axes[0].from.z(), -kBoxHalfHeight);
    EXPECT_EQ(L.axes[1].from.z(), -kBoxHalfHeight);
    for (const Eigen::Vector3d& c : boxCorners()) EXPECT_LE(cam.pixel(L.axes[2].from).x(), cam.pixel(c).x() + 1e-9);

    for (const Axis& axis : L.axes) {
      // The box lies on one side of the axis's line, its labels on the other.
      const QPointF a0 = cam.pixel(axis.from), a1 = cam.pixel(axis.to);
      QPointF normal(a0.y() - a1.y(), a1.x() - a0.x());
      normal /= std::hypot(normal.x(), normal.y());
      if (dot(normal, cam.direction(axis.outward)) < 0.0) normal = -normal;
      for (const Eigen::Vector3d& c : boxCorners()) EXPECT_LE(dot(cam.pixel(c) - a0, normal), 1e-9) << axis.coordinate;
      for (std::size_t k = 0; k < axis.ticks.size(); ++k) {
        const auto label = std::find_if(L.texts.begin(), L.texts.end(), [&](const TextItem& t) {
          return isTickLabel(L, t) && t.text == axis.ticks[k].label;
        });
        if (label == L.texts.end()) continue;  // left out: it would have overlapped another
        const QRectF r = label->bounds();
        for (const QPointF corner : {r.topLeft(), r.topRight(), r.bottomLeft(), r.bottomRight()})
          EXPECT_GT(dot(corner - a0, normal), 0.0) << axis.coordinate << " " << label->text.toStdString();
        // Beyond the tick mark, along the tick's direction from its anchor.
        const QPointF anchor = cam.pixel(axis.point(axis.boxPositions[k]));
        const QPointF offset = label->centre - anchor;
        const QPointF u = cam.direction(axis.outward);
        const double distance = std::hypot(offset.x(), offset.y());
        EXPECT_GT(distance, L.metrics.tickLength);
        EXPECT_GT(dot(offset, u), 0.0);
        EXPECT_NEAR((offset.x() * u.y() - offset.y() * u.x()) / distance, 0.0, 1e-9);
      }
      // The title too, beside the middle of the axis.
      const auto title = std::find_if(L.texts.begin(), L.texts.end(), [&](const TextItem& t) { return t.text == axis.title; });
      ASSERT_NE(title, L.texts.end()) << axis.title.toStdString();
      for (const QPointF corner : turnedBox(*title)) EXPECT_GT(dot(corner - a0, normal), 0.0) << axis.title.toStdString();
      const QPointF middle = 0.5 * (a0 + a1), along = (a1 - a0) / std::hypot(a1.x() - a0.x(), a1.y() - a0.y());
      EXPECT_NEAR(dot(title->centre - middle, along), 0.0, 1e-9) << axis.title.toStdString();
    }
    // Most ticks keep their label (the x and y axes all of them, in this figure).
    EXPECT_EQ(std::count_if(L.texts.begin(), L.texts.end(), [&](const TextItem& t) { return isTickLabel(L, t); }),
              static_cast<long>(L.axes[0].ticks.size() + L.axes[1].ticks.size() + L.axes[2].ticks.size()));
  }
}

TEST(SurfaceLayout, TextsDoNotOverlapAndStayInside) {
  for (const QSize size : kSizes) {
    SCOPED_TRACE(std::to_string(size.width()) + " x " + std::to_string(size.height()));
    const Layout L = reportLayout(size);
    ASSERT_TRUE(overlap(L.texts[0], L.texts[0]));  // the check below can see an overlap
    const QRectF image(0.0, 0.0, size.width(), size.height());
    QRectF box;
    for (const Eigen::Vector3d& c : boxCorners()) box = box.united(QRectF(L.camera.pixel(c), QSizeF(1e-9, 1e-9)));
    EXPECT_TRUE(image.contains(box));
    QRectF group = box;
    ASSERT_EQ(L.texts.size(), 17u + 3u + 1u);  // ticks, axis titles, title
    for (std::size_t a = 0; a < L.texts.size(); ++a) {
      const QRectF r = L.texts[a].bounds();
      EXPECT_TRUE(image.adjusted(1, 1, -1, -1).contains(r)) << L.texts[a].text.toStdString();
      for (std::size_t b = 0; b < a; ++b) {
        // Tick labels keep apart by their upright bounds; turned titles by their turned boxes.
        const bool ticks = isTickLabel(L, L.texts[a]) && isTickLabel(L, L.texts[b]);
        EXPECT_FALSE(ticks ? r.intersects(L.texts[b].bounds()) : overlap(L.texts[a], L.texts[b]))
            << L.texts[a].text.toStdString() << " on " << L.texts[b].text.toStdString();
      }
      if (L.texts[a].text != "Tracking error over N and dt") group = group.united(r);
    }
    // The title on top, centred, above the box and its labels.
    const TextItem& title = L.texts.back();
    EXPECT_EQ(title.text, "Tracking error over N and dt");
    EXPECT_DOUBLE_EQ(title.centre.x(), 0.5 * size.width());
    EXPECT_LE(title.bounds().bottom(), group.top());
    // The colour bar right of the box and its labels, inside the image, upright.
    const QRect bar = L.colourBar;
    EXPECT_GT(bar.left(), group.right());
    EXPECT_TRUE(QRect(QPoint(0, 0), size).contains(bar));
    EXPECT_GT(bar.height(), 5 * bar.width());
    EXPECT_LT(bar.right() + 2 * L.metrics.pad, size.width());
    // The box with its labels fills the space left of the bar fairly: at least half its width.
    EXPECT_GT(group.width(), 0.5 * bar.left());
  }
}

TEST(SurfaceLayout, CrowdedTickLabelsAreLeftOut) {
  // Long x labels (12345.0, 12345.2, ...) at a small size do not fit side by side: the
  // labels that would overlap one already placed are left out, the first is kept, and the rest
  // keep apart.
  SurfaceData d = trackingErrorExample();
  for (std::size_t j = 0; j < d.x.size(); ++j) d.x[j] = 12345.0 + static_cast<double>(j) / (d.x.size() - 1);
  for (const QSize size : {QSize(800, 500), QSize(400, 250)}) {
    SCOPED_TRACE(std::to_string(size.width()) + " x " + std::to_string(size.height()));
    const Layout L = layoutFor(d, buildMesh(d), size);
    ASSERT_EQ(text(L.axes[0].ticks), "12345.0, 12345.2, 12345.4, 12345.6, 12345.8, 12346.0");
    std::vector<const TextItem*> kept;
    for (const TextItem& t : L.texts)
      if (isTickLabel(L, t) && t.text.startsWith("1234")) kept.push_back(&t);
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.front()->text, "12345.0");
    EXPECT_LT(kept.size(), L.axes[0].ticks.size());
    for (std::size_t a = 0; a < kept.size(); ++a)
      for (std::size_t b = 0; b < a; ++b) EXPECT_FALSE(kept[a]->bounds().intersects(kept[b]->bounds()));
  }
}

}  // namespace
}  // namespace koopinv::reports::surface
