// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_validation.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/number_text.h"

namespace koopinv::reports::surface {
namespace {

std::string sizeText(QSize size) {
  return std::to_string(size.width()) + " x " + std::to_string(size.height());
}

void checkAxis(const std::vector<double>& v, const char* name) {
  if (v.size() < 2)
    throw std::invalid_argument(std::string("renderSurface: ") + name + " has " + std::to_string(v.size()) +
                                " point(s); at least 2 are needed");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(std::string("renderSurface: ") + name + "[" + std::to_string(i) + "] = " +
                                  numberText(v[i]) + " is not finite");
    if (i > 0 && !(v[i] > v[i - 1]))
      throw std::invalid_argument(std::string("renderSurface: ") + name + "[" + std::to_string(i) + "] = " +
                                  numberText(v[i]) + " is not greater than " + name + "[" + std::to_string(i - 1) +
                                  "] = " + numberText(v[i - 1]) + ": " + name + " must be strictly increasing");
  }
}

}  // namespace

void validate(const SurfaceData& d, QSize size) {
  if (size.width() <= 0 || size.height() <= 0)
    throw std::invalid_argument("renderSurface: the image size " + sizeText(size) + " is empty");
  if (size.width() > kMaxSurfaceImageSide || size.height() > kMaxSurfaceImageSide)
    throw std::invalid_argument("renderSurface: the image size " + sizeText(size) + " exceeds " +
                                std::to_string(kMaxSurfaceImageSide) + " pixels per side");
  checkAxis(d.x, "x");
  checkAxis(d.y, "y");
  if (d.z.rows() != static_cast<Eigen::Index>(d.y.size()) || d.z.cols() != static_cast<Eigen::Index>(d.x.size()))
    throw std::invalid_argument("renderSurface: z is " + std::to_string(d.z.rows()) + " x " + std::to_string(d.z.cols()) +
                                " but y has " + std::to_string(d.y.size()) + " and x has " + std::to_string(d.x.size()) +
                                " points: z must be y.size() x x.size() (one row per y, one column per x)");
  if (d.logZ) {
    for (Eigen::Index i = 0; i < d.z.rows(); ++i)
      for (Eigen::Index j = 0; j < d.z.cols(); ++j)
        if (std::isfinite(d.z(i, j)) && d.z(i, j) <= 0.0)
          throw std::invalid_argument("renderSurface: z(" + std::to_string(i) + ", " + std::to_string(j) + ") = " +
                                      numberText(d.z(i, j)) +
                                      " is not positive, but logZ is set (mark a missing point with NaN)");
  }
  bool anyCell = false;
  for (Eigen::Index i = 0; i + 1 < d.z.rows() && !anyCell; ++i)
    for (Eigen::Index j = 0; j + 1 < d.z.cols() && !anyCell; ++j)
      anyCell = std::isfinite(d.z(i, j)) && std::isfinite(d.z(i + 1, j)) && std::isfinite(d.z(i, j + 1)) &&
                std::isfinite(d.z(i + 1, j + 1));
  if (!anyCell)
    throw std::invalid_argument("renderSurface: no grid cell has four finite z values: there is no surface to draw");
}

}  // namespace koopinv::reports::surface
