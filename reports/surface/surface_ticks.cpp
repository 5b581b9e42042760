// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/surface/surface_ticks.h"

#include <algorithm>
#include <cmath>

namespace koopinv::reports::surface {
namespace {

double niceStep(double range, int target) {
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

QString numberLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0" and no 1e-17 for zero
  if (std::max(std::abs(v), step) >= 1e5 || step < 1e-4) return QString::number(v, 'g', 4);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return QString::number(v, 'f', decimals);
}

QString powerLabel(int mantissa, int exponent) {
  if (exponent == 0) return QString::number(mantissa);
  return QStringLiteral("%1e%2").arg(mantissa).arg(exponent);
}

}  // namespace

std::vector<Tick> linearTicks(double lo, double hi, int target) {
  const double step = niceStep(hi - lo, target);
  std::vector<Tick> ticks;
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1; k += 1.0) {
    const double v = std::clamp(k * step, lo, hi);
    ticks.push_back({v, numberLabel(k * step, step)});
  }
  return ticks;
}

std::vector<Tick> logTicks(double lo, double hi) {
  const double eps = 1e-9;
  const int d0 = static_cast<int>(std::ceil(lo - eps)), d1 = static_cast<int>(std::floor(hi + eps));
  std::vector<Tick> ticks;
  if (d1 - d0 + 1 >= 3) {
    int stride = 1;
    for (const int s : {1, 2, 3, 5, 10, 20, 25, 50, 100}) {
      stride = s;
      if ((d1 - d0) / s + 1 <= 7) break;
    }
    for (int d = d0; d <= d1; ++d)
      if (d % stride == 0) ticks.push_back({std::clamp(static_cast<double>(d), lo, hi), powerLabel(1, d)});
    return ticks;
  }
  for (const std::vector<int>& mantissas :
       {std::vector<int>{1, 3}, std::vector<int>{1, 2, 5}, std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    ticks.clear();
    for (int e = static_cast<int>(std::floor(lo)) - 1; e <= static_cast<int>(std::ceil(hi)); ++e)
      for (const int m : mantissas) {
        const double v = std::log10(static_cast<double>(m)) + e;
        if (v >= lo - eps && v <= hi + eps) ticks.push_back({std::clamp(v, lo, hi), powerLabel(m, e)});
      }
    if (ticks.size() >= 3) return ticks;
  }
  if (ticks.size() >= 2) return ticks;
  ticks.clear();
  for (const Tick& t : linearTicks(std::pow(10.0, lo), std::pow(10.0, hi), 4))
    ticks.push_back({std::clamp(std::log10(t.value), lo, hi), t.label});
  return ticks;
}

}  // namespace koopinv::reports::surface
