// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file identification.h
/// The identification experiments and the output matrix O (Section IV.B, Eqs. (25)-(27)), with
/// the Monte Carlo improvement of Section IV.C (Theorem 2, Eq. (32)). The fit of K from O,
/// Eqs. (28)-(29), is operator_fit.h (and regularisation.h).
///
/// | symbol | size        | meaning                                                  |
/// |--------|-------------|----------------------------------------------------------|
/// | t_j    | J           | sample times, t_j = first + (j-1) step                   |
/// | O_i    | 1 x J       | the measured outputs y_i(t_j) of the experiment driven by phi_i (Eq. (25); the paper writes them as inputs u_i, they are the plant's outputs) |
/// | O      | (2N+r) x J  | the O_i stacked (Eq. (26)), averaged over M repetitions  |
/// | O_d    | 1 x J       | y_d(t_j) (Eq. (27))                                      |
/// | M      | scalar      | repetitions of every experiment (Theorem 2)              |
///
/// Procedure:
///
///     for m = 1..M:                                  // Theorem 2: repetitions
///         for each experiment e of the design:       // per-basis: u = phi_i, one per row of O
///             apply u from x0, read y at the plan's  // simulated: stream (seed, identification, m, e)
///             reading times                          // measured: the rig's files
///         O^m = assembleOutputs(the readings)
///     O   = (1/M) sum_m O^m                          // Eq. (32), averagedOutputs
///     O_d = y_d(t_j)                                 // Eq. (27), desiredOutputs
///     K   = fitOperator(O, O_d, tau)                 // Eq. (29), operator_fit.h
///
/// Simulated and measured outputs go through the same assembly and the same average, so the same
/// numbers give the same O and the same K. Cases that differ only in M form a nest: the largest M
/// is simulated once and every member's O is the running mean at its M (nestedOutputs).

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "core/koopman_operator.h"
#include "core/plant.h"
#include "core/reference.h"
#include "core/simulation.h"
#include "core/work_pool.h"

namespace koopinv {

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

/// Rows firstRow..firstRow+rowCount-1 of experimentInputs(training, plan), the same numbers: the
/// inputs of a block of experiments, without the others.
Eigen::MatrixXd experimentInputs(const Reference& training, const ExperimentPlan& plan, Eigen::Index firstRow,
                                 Eigen::Index rowCount);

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
Eigen::MatrixXd assembleOutputs(const ExperimentPlan& plan, const Eigen::Ref<const Eigen::MatrixXd>& readings);

/// The experiments of repetition m simulated on the plant, their outputs y = C x + h recorded at
/// the grid indices `recordAt` (increasing, each <= lastStep()): experiments() x recordAt.size().
///
/// @param plant           the plant the experiments run on (the method never sees it)
/// @param discretisation  discretise(plant, plan.step, plan.hold)
/// @param inputs          experimentInputs(training reference, plan)
/// @param plan            the experiments: design, grid, disturbance
/// @param seed, repetition  name the streams: experiment e draws from (seed, identification,
///                        repetition, streamRows(plan)[e])
/// @param recordAt        the grid indices at which y is recorded
Eigen::MatrixXd simulateReadings(const Plant& plant, const Discretisation& discretisation,
                                 const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                 std::uint64_t seed, int repetition,
                                 const std::vector<Eigen::Index>& recordAt);

/// The measured output matrix O^m of one repetition m (0-based): p x J, the experiments of
/// simulateReadings read at readingSteps(plan) and assembled (assembleOutputs). Simulates the
/// plant; the method itself only sees the returned numbers. The parameters are those of
/// simulateReadings.
Eigen::MatrixXd measureOutputs(const Plant& plant, const Discretisation& discretisation,
                               const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                               std::uint64_t seed, int repetition);

/// The readings of repetition m (0-based) of a plan's experiments, experiments() x
/// readingSteps(plan).size(): simulated (simulateReadings) or measured on a rig.
using RepetitionReadings = std::function<Eigen::MatrixXd(int repetition)>;

/// Theorem 2, Eq. (32): O averaged over repetitions 0..count-1. Each repetition's readings are
/// assembled (assembleOutputs), the O^m summed in order and the sum divided by `count`
/// (count >= 1).
Eigen::MatrixXd averagedOutputs(const ExperimentPlan& plan, int count, const RepetitionReadings& readingsOf);

/// O of the plan's experiments simulated on the plant, averaged over its M repetitions
/// (Theorem 2). Repetition m always uses the same streams, so the average over M = 5 includes
/// the repetition of M = 1. Without a disturbance every repetition is the same experiment and one
/// is simulated: averaging identical numbers would change nothing but round-off. The parameters
/// are those of simulateReadings.
Eigen::MatrixXd averagedOutputs(const Plant& plant, const Discretisation& discretisation,
                                const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                std::uint64_t seed);

/// How simulatedOutputs spreads the experiments over threads and memory. The numbers do not
/// depend on it.
struct ExperimentSchedule {
  WorkPool* pool = nullptr;     ///< the threads; nullptr: all on the caller
  Eigen::Index blockRows = 0;   ///< per-basis experiments simulated together; 0: experimentBlockRows
};

/// The per-basis experiments simulated together by default: as many as keep one block's inputs
/// within about 8 MB (rows x (lastStep() + 1) doubles), a multiple of 8 from 8 to 256, and, when
/// there are fewer repetitions to simulate than threads, no more than an equal share of the
/// experiments per ceil(threads / repetitions) (so that a single repetition still uses every
/// thread). The shifted design simulates its 1 + r experiments as one block.
Eigen::Index experimentBlockRows(const ExperimentPlan& plan, int threads);
/// The same rule for `experiments` experiments of `gridPoints` grid points each, `repetitions`
/// of them simulated.
Eigen::Index experimentBlockRows(Eigen::Index experiments, Eigen::Index gridPoints, int repetitions, int threads);

/// The repetitions of a block simulated at once before their O^m are added in order (Eq. (32)):
/// as many as keep the block's O^m within about 16 MB, at least `threads` and at most the
/// repetitions simulated (M with a disturbance, else 1). More than `threads` lets threads of
/// unequal speed share them as they come free. `blockRows` is the block's experiments.
int repetitionsInFlight(const ExperimentPlan& plan, Eigen::Index blockRows, int threads);
/// The same rule for `repetitions` repetitions whose O^m of a block hold `outputDoubles` doubles.
int repetitionsInFlight(int repetitions, Eigen::Index outputDoubles, int threads);

/// averagedOutputs(plant, discretisation, experimentInputs(training, plan), plan, seed), bit for
/// bit, without the experiments' inputs of all rows at once:
///
///     for each block b of experiments (rows of O; the shifted design: one block), on the pool:
///         U_b = experimentInputs(training, plan, rows of b)
///         for m = 0..count-1, repetitionsInFlight at a time, on the pool:
///             O^m_b = the rows b of O^m (per-basis: the block's readings; shifted: assembled)
///         O_b = O^0_b + O^1_b + ... + O^(count-1)_b    in this order, element by element
///     O = O / count                                    when count > 1 (count = M, or 1 without
///                                                      a disturbance)
///
/// Each experiment's numbers do not depend on the experiments that share its batch
/// (simulateBatch), and every element of O is the same sum in the same order, so neither the
/// threads nor the block size change a bit. Memory: one block's inputs and repetitionsInFlight
/// blocks of O^m per block in flight (at most `threads` blocks), the simulation buffers of at most
/// `threads` running simulations, and O (the running sum and the mean). It is nestedOutputs with
/// the one count M.
Eigen::MatrixXd simulatedOutputs(const Plant& plant, const Discretisation& discretisation, const Reference& training,
                                 const ExperimentPlan& plan, std::uint64_t seed,
                                 const ExperimentSchedule& schedule = {});

/// The averaged outputs of a nest: plans that differ only in M. Repetition m draws from the
/// streams (seed, identification, m, e) whatever M a plan asks for (random_stream.h), so the
/// repetitions of M = 20 are the first 20 of M = 100, and one simulation of the largest M gives
/// every member's O:
///
///     for each block b, as simulatedOutputs:
///         S_b = O^0_b + O^1_b + ... + O^(m)_b          in this order, element by element
///         when m + 1 = M_k: O_(k) rows b = S_b          (the running sum at each member's M)
///     O_(k) = O_(k) / M_k                               when M_k > 1
///
/// Entry k is simulatedOutputs(plant, discretisation, training, the plan with M = repetitions[k],
/// seed, schedule) bit for bit: the same sums in the same order, the same division. Without a
/// disturbance every member simulates one repetition, as simulatedOutputs does. The plan's own
/// M is replaced by the largest of `repetitions` (each >= 1, any order, repeats allowed).
/// Memory: that of simulatedOutputs with the largest M, and one p x J matrix per member.
std::vector<Eigen::MatrixXd> nestedOutputs(const Plant& plant, const Discretisation& discretisation,
                                           const Reference& training, const ExperimentPlan& plan, std::uint64_t seed,
                                           const std::vector<int>& repetitions, const ExperimentSchedule& schedule = {});

/// Eq. (27): O_d = y_d(t_j) of the training reference at the plan's sample times (on the grid,
/// t_j = sampleSteps[j] step).
Eigen::RowVectorXd desiredOutputs(const Reference& training, const ExperimentPlan& plan);

}  // namespace koopinv
