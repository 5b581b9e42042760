// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Geometry>

namespace koopinv::reports::surface {

Mesh buildMesh(const SurfaceData& d) {
  Mesh m;
  m.nx = static_cast<int>(d.x.size());
  m.ny = static_cast<int>(d.y.size());
  const std::size_t count = static_cast<std::size_t>(m.nx) * m.ny;
  std::vector<double> v(count);
  double lo = INFINITY, hi = -INFINITY;
  m.finite.assign(count, 0);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const double z = d.z(i, j);
      const double value = !std::isfinite(z) ? NAN : d.logZ ? std::log10(z) : z;
      v[m.at(i, j)] = value;
      if (std::isfinite(value)) {
        m.finite[m.at(i, j)] = 1;
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
    }
  if (!(hi - lo > 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)}))) {  // constant z
    const double pad = d.logZ ? 0.5 : (lo != 0.0 ? 0.5 * std::abs(lo) : 1.0);
    lo -= pad;
    hi += pad;
  }
  m.zLo = lo;
  m.zHi = hi;

  m.p.assign(count, Eigen::Vector3d::Zero());
  m.t.assign(count, 0.0);
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      const int k = m.at(i, j);
      if (!m.finite[k]) continue;
      m.p[k] = Eigen::Vector3d(m.boxXY(d.x[j], d.x), m.boxXY(d.y[i], d.y), m.boxZ(v[k]));
      m.t[k] = std::clamp((v[k] - lo) / (hi - lo), 0.0, 1.0);
    }
  m.cell.assign(static_cast<std::size_t>(m.nx - 1) * (m.ny - 1), 0);
  for (int i = 0; i + 1 < m.ny; ++i)
    for (int j = 0; j + 1 < m.nx; ++j)
      m.cell[i * (m.nx - 1) + j] = m.finite[m.at(i, j)] && m.finite[m.at(i + 1, j)] && m.finite[m.at(i, j + 1)] &&
                                   m.finite[m.at(i + 1, j + 1)];
  // Normals from central differences (one-sided at the border and next to holes).
  m.n.assign(count, Eigen::Vector3d::UnitZ());
  const auto difference = [&](int i0, int j0, int i1, int j1, int i2, int j2, const Eigen::Vector3d& fallback) {
    const bool before = i1 >= 0 && j1 >= 0 && m.finite[m.at(i1, j1)];
    const bool after = i2 < m.ny && j2 < m.nx && m.finite[m.at(i2, j2)];
    if (before && after) return Eigen::Vector3d(m.p[m.at(i2, j2)] - m.p[m.at(i1, j1)]);
    if (after) return Eigen::Vector3d(m.p[m.at(i2, j2)] - m.p[m.at(i0, j0)]);
    if (before) return Eigen::Vector3d(m.p[m.at(i0, j0)] - m.p[m.at(i1, j1)]);
    return fallback;
  };
  for (int i = 0; i < m.ny; ++i)
    for (int j = 0; j < m.nx; ++j) {
      if (!m.finite[m.at(i, j)]) continue;
      const Eigen::Vector3d tx = difference(i, j, i, j - 1, i, j + 1, Eigen::Vector3d::UnitX());
      const Eigen::Vector3d ty = difference(i, j, i - 1, j, i + 1, j, Eigen::Vector3d::UnitY());
      const Eigen::Vector3d normal = tx.cross(ty);
      if (normal.norm() > 0.0) m.n[m.at(i, j)] = normal.normalized();
    }
  return m;
}

}  // namespace koopinv::reports::surface
