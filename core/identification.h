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
#include "core/reference.h"
#include "core/simulation.h"

namespace koopinv {

/// The result of Eq. (29): K with its numerical quality. Plain value.
/// The trade-off of a regularised fit over its lambda grid (regularisation.h); empty when the
/// fit is not regularised.
struct RegularisationPath {
  std::vector<double> lambda;     ///< relative to s_1^2, increasing
  std::vector<double> criterion;  ///< GCV, or the held-out RMS residual
  std::vector<double> residual;   ///< ||O_d - K_lambda^T O||_2 on all samples
  std::vector<double> norm;       ///< ||K_lambda||_2
};

struct OperatorFit {
  Eigen::VectorXd K;               ///< (2N+r) x 1
  Eigen::VectorXd singularValues;  ///< of O, decreasing
  int rank = 0;                    ///< number of singular values kept
  double threshold = 0.0;          ///< relative threshold used
  double residual = 0.0;           ///< ||O_d - K^T O||_2
  double lambda = 0.0;             ///< ridge lambda relative to s_1^2; 0 without regularisation
  RegularisationPath path;         ///< the ridge trade-off; empty without regularisation
};

/// Eq. (29) through a truncated SVD with the relative threshold. O is p x J, Od is 1 x J.
OperatorFit fitOperator(const Eigen::MatrixXd& O, const Eigen::RowVectorXd& Od,
                        double relativeThreshold);

/// How the experiments of one repetition are designed.
///
/// - per-basis (the paper's, Eqs. (25)-(26)): one experiment per basis function phi_i, 2N + r
///   experiments; row i of O is y_i(t_1..t_J).
/// - shifted: the plant is linear and time invariant, so once the start transient has died the
///   response to a shifted input is the shifted response. One long experiment driven by the
///   training reference y_d itself, run to t_J + (N - 1) dt, read at the shifted times
///   t_j - d dt, gives the 2N shift rows:
///
///       O(i, j) = y(t_j - d_i dt),      d_i = i - N + 1,
///
///   valid when the earliest shifted time t_1 - N dt lies past the transient
///   (identification.settle). The r derivative rows come from r more experiments driven by
///   y_d', ..., y_d^(r) (1 + r experiments), or, with `finite_difference`, from central finite
///   differences of the long response on the simulation grid (1 experiment): second-order
///   accurate, they lose accuracy at high frequency (relative error ~ (w step)^2 / 6) and
///   amplify measurement noise by about step^-k, so they suit noise-free data.
enum class Design { per_basis, shifted };
enum class DerivativeSource { experiments, finite_difference };

/// The study-file names: "per-basis", "shifted"; "experiments", "finite-difference".
const char* designName(Design design);
const char* derivativeSourceName(DerivativeSource source);

/// The identification experiments, as the plant would run them.
struct ExperimentPlan {
  OperatorShape shape;
  double step = 0.0;              ///< simulation step
  Eigen::Index dtSteps = 0;       ///< dt / step
  std::vector<Eigen::Index> sampleSteps;  ///< t_j / step, increasing
  int repetitions = 1;            ///< M
  Disturbance disturbance;
  Hold hold = Hold::foh;
  Design design = Design::per_basis;
  DerivativeSource derivatives = DerivativeSource::experiments;  ///< shifted design only

  /// Experiments per repetition: 2N + r (per-basis), 1 + r or 1 (shifted).
  int experiments() const;
  /// The last grid index the experiments run to: t_J, or t_J + (N - 1) dt (shifted).
  Eigen::Index lastStep() const;
};

/// The inputs of one repetition's experiments on the grid 0..lastStep(), one row per
/// experiment: the basis functions of the training reference (per-basis), or y_d and its
/// derivatives 1..r (shifted; y_d alone with finite differences).
Eigen::MatrixXd experimentInputs(const Reference& training, const ExperimentPlan& plan);

/// The central finite-difference weights of the k-th derivative on the offsets -m..m (step 1),
/// m = (k + 1) / 2, by Fornberg's algorithm (second order accurate); 2m + 1 weights.
std::vector<double> centralDifferenceWeights(int order);

/// The stream of each experiment: the row of O it stands for (per-basis: e; shifted: 0 for the
/// long experiment, 2N + k - 1 for the k-th derivative).
std::vector<std::uint64_t> streamRows(const ExperimentPlan& plan);

/// The grid indices at which every experiment's output is read: t_j (per-basis), or every
/// t_j - d dt and, with finite differences, the neighbours of t_j (shifted); increasing.
std::vector<Eigen::Index> readingSteps(const ExperimentPlan& plan);

/// O of one repetition from the experiments' outputs read at readingSteps(plan):
/// `readings` is experiments() x readingSteps(plan).size(). Simulated or measured, the same
/// numbers give the same O.
Eigen::MatrixXd assembleOutputs(const ExperimentPlan& plan, const Eigen::MatrixXd& readings);

/// The experiments of repetition m simulated on the plant, their outputs y = C x + h recorded at
/// the grid indices `recordAt` (increasing, each <= lastStep()): experiments() x recordAt.size().
Eigen::MatrixXd simulateReadings(const Plant& plant, const Discretisation& discretisation,
                                 const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                 std::uint64_t seed, int repetition,
                                 const std::vector<Eigen::Index>& recordAt);

/// The measured output matrix O^m of one repetition m (0-based): p x J, assembled from the
/// experiments of the plan's design. `inputs` is experimentInputs(...). Experiment e of
/// repetition m draws from stream (seed, identification, m, e'), e' the row of O it stands for
/// (per-basis: e; shifted: 0 for the long experiment, 2N + k - 1 for the k-th derivative).
/// Simulates the plant; the method itself only sees the returned numbers.
Eigen::MatrixXd measureOutputs(const Plant& plant, const Discretisation& discretisation,
                               const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                               std::uint64_t seed, int repetition);

/// O averaged over the plan's M repetitions (Theorem 2). Repetition m always uses the same
/// streams, so the average over M = 5 includes the repetition of M = 1.
Eigen::MatrixXd averagedOutputs(const Plant& plant, const Discretisation& discretisation,
                                const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                std::uint64_t seed);

}  // namespace koopinv
