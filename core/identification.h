// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file identification.h
/// Data-driven identification of K (Section IV.B, Eqs. (25)-(29)) with the Monte Carlo
/// improvement of Section IV.C (Theorem 2, Eq. (32)).
///
/// | symbol | size        | meaning                                                  |
/// |--------|-------------|----------------------------------------------------------|
/// | t_j    | J           | sample times, t_j = first + (j-1) step                   |
/// | O_i    | 1 x J       | measured outputs y_i(t_j) of the experiment driven by phi_i (Eq. (25); ERRATA: outputs, not inputs) |
/// | O      | (2N+r) x J  | the O_i stacked (Eq. (26)), averaged over M repetitions  |
/// | O_d    | 1 x J       | y_d(t_j) (Eq. (27))                                      |
/// | K      | (2N+r) x 1  | minimiser of ||O_d - K^T O|| (Eq. (28))                  |
///
/// Procedure:
///
///     for m = 1..M:                                  // Theorem 2: repetitions
///         for each basis function phi_i:             // one experiment each, from x0
///             apply u = phi_i, record y at t_1..t_J  // stream (seed, identification, m, i)
///         O^m = the recorded rows
///     O = (1/M) sum_m O^m                            // Eq. (32): the averaged output matrix
///     K^T = O_d O^+                                  // Eq. (29), truncated SVD of O^T:
///         s_1 >= s_2 >= ...  singular values of O
///         keep s_i > threshold * s_1                 // explicit relative rank threshold
///         K = V_k S_k^-1 U_k^T O_d^T
///
/// The relative threshold is explicit because the paper's O is numerically rank deficient
/// (rank 2 for a single sinusoid): a default of the kind max(size) eps s_1 can keep a round-off
/// singular value and change K wildly (ERRATA.md).

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "core/koopman_operator.h"
#include "core/plant.h"
#include "core/simulation.h"

namespace koopinv {

/// The result of Eq. (29): K with its numerical quality. Plain value.
struct OperatorFit {
  Eigen::VectorXd K;               ///< (2N+r) x 1
  Eigen::VectorXd singularValues;  ///< of O, decreasing
  int rank = 0;                    ///< number of singular values kept
  double threshold = 0.0;          ///< relative threshold used
  double residual = 0.0;           ///< ||O_d - K^T O||_2
};

/// Eq. (29) through a truncated SVD with the relative threshold. O is p x J, Od is 1 x J.
OperatorFit fitOperator(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od,
                        double relativeThreshold);

/// The identification experiments, as the plant would run them.
struct ExperimentPlan {
  OperatorShape shape;
  double step = 0.0;              ///< simulation step
  Eigen::Index dtSteps = 0;       ///< dt / step
  std::vector<Eigen::Index> sampleSteps;  ///< t_j / step, increasing
  int repetitions = 1;            ///< M
  Disturbance disturbance;
  Hold method = Hold::foh;
};

/// The measured output matrix O^m of one repetition m (0-based): p x J. `basis` is
/// basisOnGrid(...) over at least 0..t_J. Simulates the plant; the method itself only sees the
/// returned numbers.
Eigen::MatrixXd measureOutputs(const Plant& plant, const Discretisation& discretisation,
                               const Eigen::MatrixXd& basis, const ExperimentPlan& plan,
                               std::uint64_t seed, int repetition);

/// O averaged over the plan's M repetitions (Theorem 2). Repetition m always uses the same
/// streams, so the average over M = 5 includes the repetition of M = 1.
Eigen::MatrixXd averagedOutputs(const Plant& plant, const Discretisation& discretisation,
                                const Eigen::MatrixXd& basis, const ExperimentPlan& plan,
                                std::uint64_t seed);

}  // namespace koopinv
