// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/reference.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace koopinv {
namespace {

/// d^i/dt^i a sin(w t + p) = a w^i sin(w t + p + i pi/2), i.e. a w^i times sin, cos, -sin,
/// -cos of (w t + p) for i = 0, 1, 2, 3 (mod 4). `scale` is a w^i.
double sineDerivative(double scale, double sine, double cosine, int order) {
  switch (order % 4) {
    case 0: return scale * sine;
    case 1: return scale * cosine;
    case 2: return -scale * sine;
    default: return -scale * cosine;
  }
}

double sineDerivative(const SineComponent& c, double t, int order) {
  const double angle = c.frequency * t + c.phase;
  return sineDerivative(c.amplitude * std::pow(c.frequency, order), std::sin(angle),
                        std::cos(angle), order);
}

/// Power-basis coefficients (lowest first) of s(tau) = tau^(q+1) sum_j binom(q+j, j) (1-tau)^j.
std::vector<double> smoothStepCoefficients(int q) {
  std::vector<double> c(2 * q + 2, 0.0);
  double binomQj = 1.0;  // binom(q + j, j)
  for (int j = 0; j <= q; ++j) {
    // (1 - tau)^j = sum_m binom(j, m) (-tau)^m
    double binomJm = 1.0;
    for (int m = 0; m <= j; ++m) {
      c[q + 1 + m] += binomQj * binomJm * ((m % 2) ? -1.0 : 1.0);
      binomJm = binomJm * (j - m) / (m + 1);
    }
    binomQj = binomQj * (q + j + 1) / (j + 1);
  }
  return c;
}

double smoothStepValue(const Reference& ref, const std::vector<double>& c, double t, int order) {
  if (t <= ref.start) return order == 0 ? ref.from : 0.0;
  if (t >= ref.end) return order == 0 ? ref.to : 0.0;
  const double length = ref.end - ref.start;
  // s is symmetric, s(tau) = 1 - s(1 - tau), so s^(i)(tau) = (-1)^(i+1) s^(i)(1 - tau) for
  // i >= 1. The upper half is evaluated by this mirror: the power basis then only works where
  // tau <= 1/2, without the cancellation it suffers near tau = 1.
  double tau = (t - ref.start) / length;
  const bool mirrored = tau > 0.5;
  if (mirrored) tau = (ref.end - t) / length;
  // Horner on the order-th derivative of the polynomial.
  double value = 0.0;
  for (int m = static_cast<int>(c.size()) - 1; m >= order; --m) {
    double falling = 1.0;  // m (m-1) ... (m-order+1)
    for (int i = 0; i < order; ++i) falling *= (m - i);
    value = value * tau + c[m] * falling;
  }
  if (mirrored) value = order == 0 ? 1.0 - value : ((order % 2) ? value : -value);
  const double scaled = (ref.to - ref.from) * value / std::pow(length, order);
  return order == 0 ? ref.from + scaled : scaled;
}

}  // namespace

std::string referenceKindName(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::sine: return "sine";
    case ReferenceKind::multisine: return "multisine";
    case ReferenceKind::schroeder_multisine: return "schroeder-multisine";
    case ReferenceKind::smooth_step: return "smooth-step";
  }
  return "unknown";
}

Reference Reference::sine(double amplitude, double frequency, double phase) {
  Reference r;
  r.kind = ReferenceKind::sine;
  r.components = {SineComponent{amplitude, frequency, phase}};
  return r;
}

Reference Reference::multisine(std::vector<SineComponent> components) {
  Reference r;
  r.kind = ReferenceKind::multisine;
  r.components = std::move(components);
  return r;
}

Reference Reference::schroederMultisine(double bandMin, double bandMax, int tones,
                                        double amplitude) {
  if (tones < 1 || !(bandMin >= 0.0) || !(bandMax >= bandMin) || (tones > 1 && !(bandMax > bandMin)))
    throw std::invalid_argument("schroeder-multisine: expected 0 <= w_min < w_max and tones >= 1");
  Reference r;
  r.kind = ReferenceKind::schroeder_multisine;
  r.bandMin = bandMin;
  r.bandMax = bandMax;
  r.tones = tones;
  r.amplitude = amplitude;
  const double pi = std::numbers::pi;
  for (int k = 1; k <= tones; ++k) {
    const double w = tones > 1 ? bandMin + (k - 1) * (bandMax - bandMin) / (tones - 1) : bandMin;
    // Schroeder's phases, reduced mod 2 pi so that sin(w t + p) loses nothing to a huge p.
    const double phase = std::remainder(-pi * k * (k - 1.0) / tones, 2.0 * pi);
    r.components.push_back(SineComponent{amplitude, w, phase});
  }
  return r;
}

Reference Reference::smoothStep(double from, double to, double start, double end,
                                int relativeDegree) {
  if (!(end > start)) throw std::invalid_argument("smooth-step: expected end > start");
  Reference r;
  r.kind = ReferenceKind::smooth_step;
  r.from = from;
  r.to = to;
  r.start = start;
  r.end = end;
  r.smoothness = relativeDegree > 3 ? relativeDegree : 3;
  return r;
}

double referenceValue(const Reference& reference, double t, int order) {
  switch (reference.kind) {
    case ReferenceKind::sine:
    case ReferenceKind::multisine:
    case ReferenceKind::schroeder_multisine: {
      double sum = 0.0;
      for (const SineComponent& c : reference.components) sum += sineDerivative(c, t, order);
      return sum;
    }
    case ReferenceKind::smooth_step:
      return smoothStepValue(reference, smoothStepCoefficients(reference.smoothness), t, order);
  }
  return 0.0;
}

Eigen::MatrixXd referenceOnGrid(const Reference& reference, double step, Eigen::Index first,
                                Eigen::Index last, int maxOrder) {
  if (last < first || maxOrder < 0) throw std::invalid_argument("referenceOnGrid: empty grid");
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(maxOrder + 1, last - first + 1);
  if (reference.kind == ReferenceKind::smooth_step) {
    const std::vector<double> c = smoothStepCoefficients(reference.smoothness);
    for (Eigen::Index k = first; k <= last; ++k)
      for (int i = 0; i <= maxOrder; ++i)
        values(i, k - first) = smoothStepValue(reference, c, static_cast<double>(k) * step, i);
    return values;
  }
  for (const SineComponent& c : reference.components) {
    std::vector<double> scale(static_cast<std::size_t>(maxOrder) + 1);
    for (int i = 0; i <= maxOrder; ++i) scale[static_cast<std::size_t>(i)] = c.amplitude * std::pow(c.frequency, i);
    for (Eigen::Index k = first; k <= last; ++k) {
      const double angle = c.frequency * (static_cast<double>(k) * step) + c.phase;
      const double sine = std::sin(angle);
      const double cosine = maxOrder > 0 ? std::cos(angle) : 0.0;
      for (int i = 0; i <= maxOrder; ++i)
        values(i, k - first) += sineDerivative(scale[static_cast<std::size_t>(i)], sine, cosine, i);
    }
  }
  return values;
}

}  // namespace koopinv
