// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file plant.h
/// The plant of the paper, Eq. (2):
///
///     dx/dt = A x + B u + G w,      y = C x + h,       x(0) = x0
///
/// | symbol | size  | meaning                                  |
/// |--------|-------|------------------------------------------|
/// | A      | n x n | state matrix                             |
/// | B      | n x 1 | input vector                             |
/// | C      | 1 x n | output row                               |
/// | G      | n x 1 | disturbance input vector (w enters here) |
/// | x0     | n x 1 | initial state                            |
///
/// The transfer function from u to y, Eq. (4), is
///
///     C (sI - A)^-1 B = k (s^(n-r) + b_(n-r-1) s^(n-r-1) + ... + b_0) / (s^n + ... + a_0)
///
/// with relative degree r and high-frequency gain k = C A^(r-1) B. The Markov parameters
/// m_i = C A^i B vanish for i < r - 1 and m_(r-1) = k.
///
/// Zeros are computed without forming polynomials: on the subspace ker[C; CA; ...; CA^(r-1)]
/// (dimension n - r) the matrix A - B k^-1 C A^r is invariant, and its eigenvalues there are the
/// zeros (the zero dynamics, A_4 of Eq. (7)).
///
/// Assumptions 2-3 of the paper: r known; all poles in the open left half plane; no zero on the
/// imaginary axis; the plant is non-minimum phase (a zero with positive real part).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace koopinv {

/// A single-input single-output plant in state-space form (Eq. (2)). Plain value.
struct Plant {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  Eigen::VectorXd G;
  Eigen::VectorXd x0;

  Eigen::Index order() const { return A.rows(); }
};

/// Controllable canonical form of numerator / denominator (coefficients highest power first).
/// The denominator is made monic; A is the companion matrix with last row -a_0 ... -a_(n-1),
/// B = e_n, C = the numerator's coefficients b_0 ... b_(n-1) (lowest power first) / leading
/// denominator coefficient. G and x0 are zero. The transfer function must be strictly proper
/// (deg numerator < deg denominator) with non-zero leading coefficients, otherwise
/// std::invalid_argument.
Plant plantFromTransferFunction(const std::vector<double>& numerator,
                                const std::vector<double>& denominator);

/// Computed properties of a plant, from A, B, C only.
struct PlantProperties {
  std::vector<std::complex<double>> poles;  ///< eigenvalues of A, sorted by real part
  std::vector<std::complex<double>> zeros;  ///< transmission zeros, sorted by real part
  int relativeDegree = 0;                  ///< r: first i + 1 with C A^i B != 0
  double highFrequencyGain = 0.0;         ///< k = C A^(r-1) B
  double dcGain = 0.0;                     ///< -C A^-1 B (infinite when A is singular)
};

/// Poles, zeros, relative degree and gains. A zero transfer function (all Markov parameters
/// negligible) throws std::invalid_argument.
PlantProperties analysePlant(const Plant& plant);

/// The checks of Assumptions 2-3. Errors make the method inapplicable; warnings do not.
struct AssumptionCheck {
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

/// Compares the given relative degree with the computed one and checks pole and zero locations.
/// `tolerance` is the distance to the imaginary axis below which a pole or zero counts as on it.
AssumptionCheck checkAssumptions(const PlantProperties& properties, int givenRelativeDegree,
                                 double tolerance = 1e-9);

}  // namespace koopinv
