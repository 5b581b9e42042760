// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file simulation.h
/// Simulation of the plant (2) on a uniform grid t_k = k h, k = 0..L (h the `step`, L the last
/// grid index).
///
/// Data convention (used throughout core): a time series is one row per signal and one column
/// per grid point; a batch of m experiments is simulated at once as the m columns of the state.
///
/// Discretisations, all from the exponential of an augmented matrix (A may be singular, A^-1 is
/// never formed). With u linear between grid points (first-order hold, `foh`):
///
///     exp( [A h  B h  0  G h]     [Phi  Gz  Gr  Gw]
///          [0    0    1  0  ]  =  [ 0    1   1   0]
///          [0    0    0  0  ]     [ 0    0   1   0]
///          [0    0    0  0  ] )   [ 0    0   0   1]
///
///     x_(k+1) = Phi x_k + (Gz - Gr) u_k + Gr u_(k+1) + Gw w_k
///
/// where Gz = int_0^h e^(A s) ds B and Gr = int_0^h e^(A (h - s)) (s / h) ds B.
/// Zero-order hold (`zoh`, u held at u_k): x_(k+1) = Phi x_k + Gz u_k + Gw w_k.
/// The paper's partition method (`partition`, Section V.A, a left Riemann sum of Eq. (34)):
///
///     x_(k+1) = e^(A h) (x_k + h (B u_k + G w_k))
///
/// The process disturbance w is piecewise constant over each step under every method.
///
/// Disturbances (Section V.B, whose definition of h is circular as printed, h scaled by y itself;
/// here h is scaled by the noise-free output C x):
///
///     w_k = a_w |u_k| xi_w,      h_k = a_h |C x_k| xi_h,       xi ~ U[-1, 1]
///
/// with the variates drawn anew every `hold` seconds (a whole number of steps) and held in
/// between: at grid point k the draw index is floor(k / holdSteps). Each experiment has its
/// own stream (random_stream.h).
///
/// The step loop (simulateBatch) runs on xi_k = x_k - Gr u_k, which folds the first-order hold's
/// two input terms into one, with d = Phi Gr + (Gz - Gr) (the drive) and f = C Gr:
///
///     xi_(k+1) = Phi xi_k + d u_k + Gw w_k,      C x_k = C xi_k + f u_k,
///
/// every component summed in one fixed order, for experiment j:
///
///     w_j    = a_w (|u_j| xi_w,j)
///     xi'_i  = ((d_i u_j + Gw_i w_j) + Phi_i1 xi_1) + ... + Phi_in xi_n      (no Gw term when a_w = 0)
///     y_j    = ((f u_j + C_1 xi_1) + ... + C_n xi_n),   measured y_j + (a_h |y_j|) xi_h,j
///
/// The experiments are the lanes of vector registers (a block of them advanced by one pass of
/// the same operations; the last block overlaps the one before it when the experiments do not
/// fill it, computing some experiments twice, identically). The widest instruction set the
/// machine runs is used (baseline x86-64 SSE2, AVX2, AVX-512); all perform these IEEE
/// multiplications and additions in this order, never fused (core is built with
/// -ffp-contract=off), so an experiment's numbers are the same bytes on every path, on every
/// x86-64 machine, whatever experiments share its batch.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "core/plant.h"

namespace koopinv {

enum class Hold { foh, zoh, partition };

/// The study-file name: "foh", "zoh", "partition".
const char* holdName(Hold hold);

/// The step-invariant matrices for one (plant, step, hold). Plain value.
struct Discretisation {
  Hold hold = Hold::foh;
  double step = 0.0;
  Eigen::MatrixXd Phi;         ///< n x n, e^(A h)
  Eigen::VectorXd inputNow;    ///< n x 1, coefficient of u_k
  Eigen::VectorXd inputNext;   ///< n x 1, coefficient of u_(k+1) (zero unless foh)
  Eigen::VectorXd disturbance; ///< n x 1, coefficient of w_k
};

Discretisation discretise(const Plant& plant, double step, Hold hold);

/// Disturbance levels a_w, a_h and the hold time of the variates.
struct Disturbance {
  double w = 0.0;
  double h = 0.0;
  double hold = 0.01;  ///< seconds, a whole multiple of the step

  bool active() const { return w != 0.0 || h != 0.0; }
};

/// The vector instructions of the step loop. The numbers do not depend on them.
enum class InstructionSet { sse2, avx2, avx512 };

/// "sse2", "avx2", "avx512".
const char* instructionSetName(InstructionSet set);

/// The instruction sets this machine (processor and operating system) runs, widest last;
/// sse2 always.
std::vector<InstructionSet> supportedInstructionSets();

/// What to simulate: m experiments from x0 on the grid 0..L.
struct BatchRequest {
  /// m x (at least L + 1) input samples u_k (one row per experiment).
  const Eigen::MatrixXd* inputs = nullptr;
  /// L: the last grid index simulated.
  Eigen::Index steps = 0;
  /// Grid indices at which the output is recorded (increasing, each <= L).
  std::vector<Eigen::Index> recordAt;
  Disturbance disturbance;
  /// One stream key per experiment (used only when the disturbance is active).
  std::vector<std::uint64_t> streams;
  /// Stop when |u| or |y| exceeds this bound or a value is not finite (infinity: never).
  double divergenceBound = 0.0;
  /// The instruction set of the step loop; empty: the widest supportedInstructionSets() holds.
  /// One that the machine does not run is refused (std::invalid_argument).
  std::optional<InstructionSet> instructionSet;
};

struct BatchResult {
  Eigen::MatrixXd measured;  ///< m x R outputs y = C x + h at the recorded grid points
  Eigen::MatrixXd clean;     ///< m x R noise-free outputs C x
  bool diverged = false;
  Eigen::Index divergedAt = -1;  ///< grid index of the first bad value, or -1
};

/// Simulates the batch. The step loop does not allocate. Throws std::invalid_argument for an
/// inconsistent request (sizes, hold not a multiple of the step, an instruction set the machine
/// does not run).
BatchResult simulateBatch(const Plant& plant, const Discretisation& discretisation,
                          const BatchRequest& request);

/// One input u applied from x0 on the grid 0..u.size() - 1, the output recorded at every grid
/// point: the single experiment of tracking, and of the rig playing a feedforward input.
///
/// @param plant, discretisation  the plant and discretise(plant, step, hold)
/// @param u               the input samples u_k, one per grid point
/// @param disturbance     w and h (simulation.h, Disturbances)
/// @param stream          the experiment's stream key (used only when the disturbance is active)
/// @param divergenceBound stop when |u| or |y| exceeds it, as simulateBatch does (infinity: never)
BatchResult simulateInput(const Plant& plant, const Discretisation& discretisation,
                          const Eigen::Ref<const Eigen::RowVectorXd>& u, const Disturbance& disturbance,
                          std::uint64_t stream, double divergenceBound);

/// Number of steps of `span` seconds when it lies on the grid of `step`, within 1e-9 relative
/// of a whole number; -1 otherwise.
Eigen::Index wholeSteps(double span, double step);

}  // namespace koopinv
