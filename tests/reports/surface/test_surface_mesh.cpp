// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh of the surface figure (reports/surface/surface_mesh.h), without GL: the map to box
// coordinates and the colour coordinate against their formulas, the display range (log and
// constant z), the holes around missing points, and the normals of planes, which central and
// one-sided differences both give exactly.
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "reports/surface/surface_camera.h"
#include "reports/surface/surface_mesh.h"

namespace koopinv::reports::surface {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// z(i, j) = f(x[j], y[i]).
template <class F>
SurfaceData grid(std::vector<double> x, std::vector<double> y, F f, bool logZ) {
  SurfaceData d;
  d.x = std::move(x);
  d.y = std::move(y);
  d.z.resize(static_cast<Eigen::Index>(d.y.size()), static_cast<Eigen::Index>(d.x.size()));
  for (std::size_t i = 0; i < d.y.size(); ++i)
    for (std::size_t j = 0; j < d.x.size(); ++j) d.z(i, j) = f(d.x[j], d.y[i]);
  d.logZ = logZ;
  return d;
}

const std::vector<double> kX = {2.0, 3.0, 7.0, 10.0, 18.0, 20.0};  // not evenly spaced
const std::vector<double> kY = {0.05, 0.1, 0.4, 0.45, 1.0};

TEST(SurfaceMesh, PointsMapOntoTheBox) {
  const SurfaceData d = grid(kX, kY, [](double x, double y) { return 3.0 * x - 10.0 * y; }, false);
  const Mesh m = buildMesh(d);
  ASSERT_EQ(m.nx, 6);
  ASSERT_EQ(m.ny, 5);
  const double lo = 3.0 * 2.0 - 10.0 * 1.0, hi = 3.0 * 20.0 - 10.0 * 0.05;
  EXPECT_DOUBLE_EQ(m.zLo, lo);
  EXPECT_DOUBLE_EQ(m.zHi, hi);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const int k = m.at(i, j);
      const double z = d.z(i, j);
      EXPECT_NEAR(m.p[k].x(), -1.0 + 2.0 * (kX[j] - 2.0) / 18.0, 1e-15);
      EXPECT_NEAR(m.p[k].y(), -1.0 + 2.0 * (kY[i] - 0.05) / 0.95, 1e-15);
      EXPECT_NEAR(m.p[k].z(), -kBoxHalfHeight + 2.0 * kBoxHalfHeight * (z - lo) / (hi - lo), 1e-15);
      EXPECT_NEAR(m.t[k], (z - lo) / (hi - lo), 1e-15);
    }
  // The grid's corners are the box's corners; the lowest point is the floor, the highest the top.
  EXPECT_EQ(m.p[m.at(0, 0)].head<2>(), Eigen::Vector2d(-1.0, -1.0));
  EXPECT_EQ(m.p[m.at(4, 5)].head<2>(), Eigen::Vector2d(1.0, 1.0));
  EXPECT_DOUBLE_EQ(m.p[m.at(4, 0)].z(), -kBoxHalfHeight);
  EXPECT_DOUBLE_EQ(m.p[m.at(0, 5)].z(), kBoxHalfHeight);
  EXPECT_DOUBLE_EQ(m.t[m.at(4, 0)], 0.0);
  EXPECT_DOUBLE_EQ(m.t[m.at(0, 5)], 1.0);
}

TEST(SurfaceMesh, LogZUsesDecades) {
  // z from 1e-6 to 1e-1: display values -6 .. -1, and t is the fraction of the decades.
  const SurfaceData d = grid(kX, kY, [](double x, double y) { return std::pow(10.0, -6.0 + 5.0 * (x - 2.0) / 18.0 * y); }, true);
  const Mesh m = buildMesh(d);
  const double lo = std::log10(d.z.minCoeff()), hi = std::log10(d.z.maxCoeff());
  EXPECT_DOUBLE_EQ(m.zLo, lo);
  EXPECT_DOUBLE_EQ(m.zHi, hi);
  EXPECT_NEAR(lo, -6.0, 1e-12);
  EXPECT_NEAR(hi, -1.0, 1e-12);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) EXPECT_NEAR(m.t[m.at(i, j)], (std::log10(d.z(i, j)) - lo) / (hi - lo), 1e-14);
}

TEST(SurfaceMesh, ConstantZIsPadded) {
  const auto constant = [](double value, bool logZ) {
    return buildMesh(grid(kX, kY, [=](double, double) { return value; }, logZ));
  };
  const Mesh log = constant(3e-4, true);  // half a decade either side
  EXPECT_DOUBLE_EQ(log.zLo, std::log10(3e-4) - 0.5);
  EXPECT_DOUBLE_EQ(log.zHi, std::log10(3e-4) + 0.5);
  const Mesh negative = constant(-4.0, false);  // half of |z| either side
  EXPECT_DOUBLE_EQ(negative.zLo, -6.0);
  EXPECT_DOUBLE_EQ(negative.zHi, -2.0);
  const Mesh zero = constant(0.0, false);  // 1 either side
  EXPECT_DOUBLE_EQ(zero.zLo, -1.0);
  EXPECT_DOUBLE_EQ(zero.zHi, 1.0);
  for (const Mesh* m : {&log, &negative, &zero})
    for (std::size_t k = 0; k < m->p.size(); ++k) {
      EXPECT_NEAR(m->t[k], 0.5, 1e-12);  // the middle of the colour map
      EXPECT_NEAR(m->p[k].z(), 0.0, 1e-12);  // the middle of the box
      EXPECT_NEAR((m->n[k] - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
    }
}

/// The cells (i, j) that are not drawn.
std::set<std::pair<int, int>> holes(const Mesh& m) {
  std::set<std::pair<int, int>> h;
  for (int i = 0; i + 1 < m.ny; ++i)
    for (int j = 0; j + 1 < m.nx; ++j)
      if (!m.cellDrawn(i, j)) h.insert({i, j});
  return h;
}

TEST(SurfaceMesh, MissingPointsLeaveHoles) {
  const SurfaceData full = grid(kX, kY, [](double x, double y) { return 1.0 + x * y; }, true);
  const Mesh fullMesh = buildMesh(full);
  EXPECT_TRUE(holes(fullMesh).empty());
  for (int k = 0; k < fullMesh.nx * fullMesh.ny; ++k) EXPECT_TRUE(fullMesh.finite[k]);

  // An inner point: the four cells around it.
  SurfaceData d = full;
  d.z(2, 3) = kNaN;
  Mesh m = buildMesh(d);
  EXPECT_EQ(holes(m), (std::set<std::pair<int, int>>{{1, 2}, {1, 3}, {2, 2}, {2, 3}}));
  EXPECT_FALSE(m.finite[m.at(2, 3)]);
  // The range is that of the finite values (the missing point was not an extreme).
  EXPECT_EQ(m.zLo, fullMesh.zLo);
  EXPECT_EQ(m.zHi, fullMesh.zHi);

  // A corner: one cell; a border point: two; infinities are missing points too.
  d = full;
  d.z(0, 0) = kInf;
  d.z(4, 2) = -kInf;
  m = buildMesh(d);
  EXPECT_EQ(holes(m), (std::set<std::pair<int, int>>{{0, 0}, {3, 1}, {3, 2}}));

  // Outside the grid no cell is drawn.
  EXPECT_FALSE(fullMesh.cellDrawn(-1, 0));
  EXPECT_FALSE(fullMesh.cellDrawn(0, -1));
  EXPECT_FALSE(fullMesh.cellDrawn(fullMesh.ny - 1, 0));
  EXPECT_FALSE(fullMesh.cellDrawn(0, fullMesh.nx - 1));
  EXPECT_TRUE(fullMesh.cellDrawn(fullMesh.ny - 2, fullMesh.nx - 2));
}

TEST(SurfaceMesh, PlanesHaveTheirNormal) {
  // z = a x + b y is a plane in box coordinates too, Z = cX X + cY Y + c0 with
  // cX = 2 h a (x_last - x_first) / 2 / (zHi - zLo) (and cY alike), so every normal is
  // unit(-cX, -cY, 1): central differences inside, one-sided ones at the border and next to
  // the holes give it alike. Checked on the points of drawn cells.
  for (const auto& [a, b] : {std::pair{3.0, -10.0}, std::pair{-0.5, 40.0}, std::pair{0.0, 1.0}}) {
    SurfaceData d = grid(kX, kY, [a = a, b = b](double x, double y) { return a * x + b * y; }, false);
    d.z(2, 2) = kNaN;
    d.z(0, 5) = kNaN;
    const Mesh m = buildMesh(d);
    const double cX = kBoxHalfHeight * a * (kX.back() - kX.front()) / (m.zHi - m.zLo);
    const double cY = kBoxHalfHeight * b * (kY.back() - kY.front()) / (m.zHi - m.zLo);
    const Eigen::Vector3d expected = Eigen::Vector3d(-cX, -cY, 1.0).normalized();
    int checked = 0;
    for (int i = 0; i < m.ny; ++i)
      for (int j = 0; j < m.nx; ++j) {
        if (!(m.cellDrawn(i, j) || m.cellDrawn(i - 1, j) || m.cellDrawn(i, j - 1) || m.cellDrawn(i - 1, j - 1))) continue;
        ++checked;
        EXPECT_NEAR((m.n[m.at(i, j)] - expected).norm(), 0.0, 1e-12) << a << ", " << b << " at " << i << ", " << j;
      }
    EXPECT_GE(checked, 26);
  }
}

TEST(SurfaceMesh, NormalsLeanAwayFromTheSlope) {
  // A ridge along y, highest at x = 0.5: on its steep rising side the normals lean towards -x,
  // on its falling side towards +x, on the crest neither; all are unit vectors pointing up.
  std::vector<double> x, y;
  for (int k = 0; k <= 20; ++k) x.push_back(k / 20.0);
  for (int k = 0; k <= 5; ++k) y.push_back(k / 5.0);
  const Mesh m = buildMesh(grid(x, y, [](double u, double) { return std::exp(-(u - 0.5) * (u - 0.5) / 0.02); }, false));
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const Eigen::Vector3d& n = m.n[m.at(i, j)];
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      EXPECT_GT(n.z(), 0.0);
      EXPECT_NEAR(n.y(), 0.0, 1e-12);
      if (j >= 5 && j < 10) {
        EXPECT_LT(n.x(), -0.3) << j;
      } else if (j > 10 && j <= 15) {
        EXPECT_GT(n.x(), 0.3) << j;
      } else if (j == 10) {
        EXPECT_NEAR(n.x(), 0.0, 1e-12);
      }
    }
}

}  // namespace
}  // namespace koopinv::reports::surface
