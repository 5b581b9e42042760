// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file differentiator.h
/// A smoothing differentiator for sampled trajectories that come without their derivatives
/// (a measured or hand-made y_d): Savitzky-Golay (1964). At each sample the polynomial of
/// degree p that fits the 2m + 1 samples around it in least squares is differentiated there:
///
///     y^(i)(t_k) ~ i! c_i / h^i,     c = argmin || y_(k-m..k+m) - V c ||,   V(o, j) = o^j,
///     o = -m..m, j = 0..p,
///
/// i.e. a fixed filter w_i = i! (V^+)(i, :) applied to the samples. Beyond the ends the series
/// is held at its first and last values (the convention of an input that is constant outside
/// its range): within m samples of an end the estimates are biased towards that constant, and
/// beyond the ends the derivatives are zero. Requires p >= i and 2m + 1 > p.
/// Exact for polynomials of degree <= p; noise is attenuated, high frequencies (above about
/// (p + 1) / (m h)) are lost.

#include <vector>

#include <Eigen/Dense>

namespace koopinv {

/// The filter of the `order`-th derivative at the centre of 2 halfWidth + 1 unit-spaced samples.
std::vector<double> savitzkyGolayWeights(int order, int degree, int halfWidth);

/// y and its derivatives 1..maxOrder on the grid of `step`: a (maxOrder + 1) x y.size() matrix,
/// row 0 the samples themselves.
Eigen::MatrixXd smoothedDerivatives(const Eigen::RowVectorXd& y, double step, int maxOrder,
                                    int degree, int halfWidth);

}  // namespace koopinv
