// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file reference.h
/// Desired outputs y_d(t) with exact derivatives y_d^(i)(t) (Assumption 4: r times
/// continuously differentiable and bounded). Never finite differences.
///
/// Kinds:
/// - sine:        y_d = a sin(w t + p),             y_d^(i) = a w^i sin(w t + p + i pi/2)
/// - multisine:   the sum of sine components
/// - schroeder-multisine: `tones` sines of equal amplitude a at frequencies linearly spaced over
///                [w_min, w_max] (w_k = w_min + (k - 1)(w_max - w_min)/(tones - 1); the single
///                tone is at w_min), with Schroeder's phases p_k = -pi k (k - 1) / tones,
///                which keep the crest factor low (Schroeder 1970). A training signal: it
///                excites every frequency of the band, so O has full rank when the band
///                reaches about pi/dt.
/// - smooth-step: from `from` to `to` between `start` and `end` by the polynomial of degree
///                2q + 1 in tau = (t - start) / (end - start),
///                    s(tau) = tau^(q+1) sum_(j=0..q) binom(q+j, j) (1 - tau)^j,
///                whose first q derivatives vanish at tau = 0 and tau = 1; q = max(3, r).
///                y_d = from + (to - from) s(tau), constant outside [start, end].

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace koopinv {

struct SineComponent {
  double amplitude = 0.0;
  double frequency = 0.0;  ///< rad/s
  double phase = 0.0;      ///< rad
};

enum class ReferenceKind { sine, multisine, schroeder_multisine, smooth_step };

/// The name used in study files: "sine", "multisine", "schroeder-multisine", "smooth-step".
std::string referenceKindName(ReferenceKind kind);

/// A desired output. Plain value; the fields that apply depend on `kind`.
struct Reference {
  ReferenceKind kind = ReferenceKind::sine;
  std::vector<SineComponent> components;  ///< sine (one), multisine, schroeder-multisine
  double bandMin = 0.0, bandMax = 0.0;  ///< schroeder-multisine: the band, rad/s
  int tones = 0;                          ///< schroeder-multisine
  double amplitude = 0.0;                 ///< schroeder-multisine: per tone
  double from = 0.0, to = 1.0, start = 0.0, end = 1.0;  ///< smooth-step
  int smoothness = 3;  ///< smooth-step: q, the number of derivatives that vanish at the ends

  static Reference sine(double amplitude, double frequency, double phase);
  static Reference multisine(std::vector<SineComponent> components);
  /// Requires 0 <= w_min <= w_max and tones >= 1 (w_min < w_max when tones > 1).
  static Reference schroederMultisine(double bandMin, double bandMax, int tones,
                                      double amplitude);
  /// q = max(3, relativeDegree).
  static Reference smoothStep(double from, double to, double start, double end,
                              int relativeDegree);
};

/// y_d^(order)(t), order >= 0 (exact).
double referenceValue(const Reference& reference, double t, int order);

/// y_d^(i)(k step) for i = 0..maxOrder (rows) and k = first..last (columns); the same numbers as
/// referenceValue, computed with each sine's sin and cos shared by all orders.
Eigen::MatrixXd referenceOnGrid(const Reference& reference, double step, Eigen::Index first,
                                Eigen::Index last, int maxOrder);

}  // namespace koopinv
