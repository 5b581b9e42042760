// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file model_inverse.h
/// Model-based inverses of a known plant, for comparison only: the data-driven method never
/// sees A, B, C. Both give the input u that makes y = C x follow y_d exactly in continuous time.
///
/// | symbol | size        | meaning                                                   |
/// |--------|-------------|-----------------------------------------------------------|
/// | L      | r x n       | [C; C A; ...; C A^(r-1)]                                  |
/// | k      | scalar      | C A^(r-1) B, the high-frequency gain                      |
/// | xi     | r x 1       | (y_d, y_d', ..., y_d^(r-1)) = L x                         |
/// | P      | n x r       | L^+ (range orthogonal to ker L)                           |
/// | Z      | n x (n-r)   | orthonormal basis of ker L                                |
/// | eta    | (n-r) x 1   | Z^T x, the internal state                                 |
/// | A_z    | (n-r)^2     | Z^T (A - B k^-1 C A^r) Z: the zero dynamics, eigenvalues = zeros |
///
/// With u = (y_d^(r) - C A^r x) / k the state splits as x = P xi + Z eta and
///
///     eta' = A_z eta + v(t),     v = Z^T Abar P xi + Z^T B k^-1 y_d^(r),
///     Abar = A - B k^-1 C A^r.
///
/// - Causal inverse: eta integrated forward from eta(0) = Z^T x0. A right-half-plane zero
///   makes A_z unstable and u grows like e^(Re z t): it diverges.
/// - Stable inverse (Devasia, Chen and Paden 1996): the bounded, non-causal solution. A_z is
///   split into its stable and unstable invariant subspaces (matrix sign function); the stable
///   part is integrated forward from the far past, the unstable part backward from the far
///   future, each started at the equilibrium of the forcing held at its end value and run
///   long enough that the start's error has decayed below round-off.
///
/// The forcing v is linear between grid points (exact exponential discretisation of that
/// hold), so u is accurate to O(step^2). Inputs are returned on the grid t_k = k step,
/// k = 0..steps (data convention of simulation.h).
///
/// Stable inverse, step by step:
///
///     S = sign(A_z)                          scaled Newton iteration (defective zeros too)
///     Q_s, Q_u = ranges of (I - S)/2, (I + S)/2   rank-revealing QR; ranks = zero counts
///     T = [Q_s Q_u];  T^-1 A_z T = diag(A_s, A_u);  w = T^-1 v
///     eta_s: forward from t = -N_s step, eta_s = -A_s^-1 w_s there
///     eta_u: backward from t = (steps + N_u) step, eta_u = -A_u^-1 w_u there
///     eta = Q_s eta_s + Q_u eta_u
///
/// Extension: N = ceil(37 / (min |Re z| step)) whole steps for the zeros z of that block
/// (e^-37 = 8.5e-17), capped at 2,000,000 steps per side so a slow zero cannot make the run
/// unbounded. Beyond the cap (|Re z| < 37 / (2e6 step), 1.85e-3 /s at step 0.01) the start
/// error is e^(-|Re z| 2e6 step) relative to the forcing's size; it is zero whenever the
/// reference is constant beyond the grid's ends, as the start is then the exact equilibrium.
///
/// Input checks (std::invalid_argument, the message names the parameter): `relativeDegree`
/// must equal the one analysePlant computes from the Markov parameters; step > 0 and finite;
/// steps >= 0; for the stable inverse no zero within 1e-9 of the imaginary axis (the default
/// tolerance of checkAssumptions).

#include <Eigen/Dense>

#include "core/plant.h"
#include "core/reference.h"

namespace koopinv {

/// The bounded non-causal inverse input, 1 x (steps + 1). `relativeDegree` must be the
/// plant's; no zero may lie on the imaginary axis. Throws std::invalid_argument otherwise.
Eigen::RowVectorXd stableInverseInput(const Plant& plant, int relativeDegree,
                                      const Reference& reference, double step,
                                      Eigen::Index steps);

/// The naive causal inverse input, 1 x (steps + 1); grows without bound for a non-minimum
/// phase plant (values may overflow to infinity: the caller detects divergence).
Eigen::RowVectorXd causalInverseInput(const Plant& plant, int relativeDegree,
                                      const Reference& reference, double step,
                                      Eigen::Index steps);

}  // namespace koopinv
