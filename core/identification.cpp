// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/identification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/SVD>

#include "core/random_stream.h"

namespace koopinv {

const char* designName(Design design) {
  switch (design) {
    case Design::per_basis: return "per-basis";
    case Design::shifted: return "shifted";
  }
  return "unknown";
}

const char* derivativeSourceName(DerivativeSource source) {
  switch (source) {
    case DerivativeSource::experiments: return "experiments";
    case DerivativeSource::finite_difference: return "finite-difference";
  }
  return "unknown";
}

int ExperimentPlan::experiments() const {
  if (design == Design::per_basis) return shape.size();
  return derivatives == DerivativeSource::experiments ? 1 + shape.r : 1;
}

Eigen::Index ExperimentPlan::lastStep() const {
  if (sampleSteps.empty()) throw std::invalid_argument("ExperimentPlan: no samples");
  if (design == Design::per_basis) return sampleSteps.back();
  const Eigen::Index shifted = sampleSteps.back() + (shape.N - 1) * dtSteps;
  // Finite differences read up to (r + 1) / 2 steps past t_J.
  const Eigen::Index differences =
      derivatives == DerivativeSource::finite_difference ? sampleSteps.back() + (shape.r + 1) / 2 : 0;
  return std::max(shifted, differences);
}

Eigen::MatrixXd experimentInputs(const Reference& training, const ExperimentPlan& plan) {
  const Eigen::Index last = plan.lastStep();
  if (plan.design == Design::per_basis)
    return basisOnGrid(training, plan.shape, plan.step, plan.dtSteps, last);  // Eq. (25): u = phi_i
  const int orders = plan.derivatives == DerivativeSource::experiments ? plan.shape.r : 0;
  return referenceOnGrid(training, plan.step, 0, last, orders);  // y_d, y_d', ..., y_d^(r)
}

Eigen::MatrixXd experimentInputs(const Reference& training, const ExperimentPlan& plan, Eigen::Index firstRow,
                                 Eigen::Index rowCount) {
  const Eigen::Index last = plan.lastStep();
  if (firstRow < 0 || rowCount < 1 || firstRow + rowCount > plan.experiments())
    throw std::invalid_argument("experimentInputs: the rows lie outside the plan's experiments");
  if (plan.design == Design::per_basis)  // Eq. (25): u = phi_i
    return basisRowsOnGrid(training, plan.shape, plan.step, plan.dtSteps, firstRow, rowCount, 0, last);
  const int orders = plan.derivatives == DerivativeSource::experiments ? plan.shape.r : 0;
  return referenceOnGrid(training, plan.step, 0, last, orders).middleRows(firstRow, rowCount);
}

std::vector<double> centralDifferenceWeights(int order) {
  if (order < 1) throw std::invalid_argument("centralDifferenceWeights: expected order >= 1");
  const int m = (order + 1) / 2;
  const int n = 2 * m + 1;
  // Fornberg (1988): weights c[j][k] of the k-th derivative at 0 on the nodes x_0..x_(n-1).
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = i - m;
  std::vector<std::vector<double>> c(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(order) + 1, 0.0));
  c[0][0] = 1.0;
  double c1 = 1.0;
  for (int i = 1; i < n; ++i) {
    double c2 = 1.0;
    const int top = std::min(i, order);
    for (int j = 0; j < i; ++j) {
      const double c3 = x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)];
      c2 *= c3;
      for (int k = top; k >= 0; --k) {
        const auto sj = static_cast<std::size_t>(j), si = static_cast<std::size_t>(i), sk = static_cast<std::size_t>(k);
        if (j == i - 1) {
          const double previous = k > 0 ? c[static_cast<std::size_t>(i - 1)][sk - 1] : 0.0;
          c[si][sk] = c1 * (k * previous - x[static_cast<std::size_t>(i - 1)] * c[static_cast<std::size_t>(i - 1)][sk]) / c2;
        }
        c[sj][sk] = (x[si] * c[sj][sk] - (k > 0 ? k * c[sj][sk - 1] : 0.0)) / c3;
      }
    }
    c1 = c2;
  }
  std::vector<double> weights(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) weights[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(i)][static_cast<std::size_t>(order)];
  return weights;
}

std::vector<std::uint64_t> streamRows(const ExperimentPlan& plan) {
  std::vector<std::uint64_t> rows;
  if (plan.design == Design::per_basis) {
    for (int i = 0; i < plan.shape.size(); ++i) rows.push_back(static_cast<std::uint64_t>(i));
  } else {
    rows.push_back(0);
    for (int k = 1; k < plan.experiments(); ++k) rows.push_back(static_cast<std::uint64_t>(2 * plan.shape.N + k - 1));
  }
  return rows;
}

std::vector<Eigen::Index> readingSteps(const ExperimentPlan& plan) {
  if (plan.design == Design::per_basis) return plan.sampleSteps;
  // Shifted: t_j - d dt for every shift and, for finite differences, the neighbours of each t_j.
  const OperatorShape& shape = plan.shape;
  std::vector<Eigen::Index> read;
  for (const Eigen::Index k : plan.sampleSteps) {
    for (int i = 0; i < 2 * shape.N; ++i) read.push_back(k - shape.shiftOf(i) * plan.dtSteps);
    if (plan.derivatives == DerivativeSource::finite_difference)
      for (int o = -(shape.r + 1) / 2; o <= (shape.r + 1) / 2; ++o) read.push_back(k + o);
  }
  std::sort(read.begin(), read.end());
  read.erase(std::unique(read.begin(), read.end()), read.end());
  if (read.front() < 0) throw std::invalid_argument("readingSteps: a shifted sample time lies before t = 0");
  return read;
}

Eigen::MatrixXd assembleOutputs(const ExperimentPlan& plan, const Eigen::Ref<const Eigen::MatrixXd>& readings) {
  const OperatorShape& shape = plan.shape;
  const std::vector<Eigen::Index> read = readingSteps(plan);
  if (readings.rows() != plan.experiments() || readings.cols() != static_cast<Eigen::Index>(read.size()))
    throw std::invalid_argument("assembleOutputs: the readings do not match the plan");
  if (plan.design == Design::per_basis) return readings;  // Eq. (25)-(26): one row per phi_i

  const Eigen::Index J = static_cast<Eigen::Index>(plan.sampleSteps.size());
  const auto column = [&](Eigen::Index k) {
    return static_cast<Eigen::Index>(std::lower_bound(read.begin(), read.end(), k) - read.begin());
  };
  Eigen::MatrixXd O(shape.size(), J);
  for (Eigen::Index j = 0; j < J; ++j) {
    const Eigen::Index k = plan.sampleSteps[static_cast<std::size_t>(j)];
    for (int i = 0; i < 2 * shape.N; ++i) O(i, j) = readings(0, column(k - shape.shiftOf(i) * plan.dtSteps));
    for (int order = 1; order <= shape.r; ++order) {
      double value = 0.0;
      if (plan.derivatives == DerivativeSource::experiments) {
        value = readings(order, column(k));  // the response to y_d^(order)
      } else {
        const std::vector<double> w = centralDifferenceWeights(order);
        const int m = (order + 1) / 2;
        for (int o = -m; o <= m; ++o) value += w[static_cast<std::size_t>(o + m)] * readings(0, column(k + o));
        value /= std::pow(plan.step, order);
      }
      O(2 * shape.N + order - 1, j) = value;
    }
  }
  return O;
}

namespace {

/// The experiments whose inputs are the rows of `inputs` and whose streams are the rows
/// `rows` (streamRows of the plan, one per input row), repetition m, recorded at `recordAt`.
Eigen::MatrixXd simulateRows(const Plant& plant, const Discretisation& discretisation, const Eigen::MatrixXd& inputs,
                             const ExperimentPlan& plan, const std::uint64_t* rows, std::uint64_t seed, int repetition,
                             const std::vector<Eigen::Index>& recordAt) {
  BatchRequest request;
  request.inputs = &inputs;
  request.steps = plan.lastStep();  // each experiment runs from x0 to its last reading
  request.recordAt = recordAt;
  request.disturbance = plan.disturbance;
  request.divergenceBound = std::numeric_limits<double>::infinity();
  if (plan.disturbance.active())
    for (Eigen::Index e = 0; e < inputs.rows(); ++e)
      request.streams.push_back(streamKey(seed, Phase::identification, static_cast<std::uint64_t>(repetition), rows[e]));
  return simulateBatch(plant, discretisation, request).measured;
}

void checkDiscretisation(const Discretisation& disc, const ExperimentPlan& plan) {
  if (plan.sampleSteps.empty() || plan.repetitions < 1)
    throw std::invalid_argument("averagedOutputs: expected samples and at least one repetition");
  if (disc.hold != plan.hold || disc.step != plan.step)
    throw std::invalid_argument("averagedOutputs: the discretisation does not match the plan");
}

/// Without disturbance every repetition is the same experiment: averaging would change nothing
/// but round-off, so one is simulated.
int simulatedRepetitions(const ExperimentPlan& plan) { return plan.disturbance.active() ? plan.repetitions : 1; }

}  // namespace

Eigen::MatrixXd simulateReadings(const Plant& plant, const Discretisation& discretisation,
                                 const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                 std::uint64_t seed, int repetition, const std::vector<Eigen::Index>& recordAt) {
  if (inputs.rows() != plan.experiments() || inputs.cols() <= plan.lastStep())
    throw std::invalid_argument("simulateReadings: the inputs do not match the plan");
  const std::vector<std::uint64_t> rows = streamRows(plan);
  return simulateRows(plant, discretisation, inputs, plan, rows.data(), seed, repetition, recordAt);
}

Eigen::MatrixXd measureOutputs(const Plant& plant, const Discretisation& discretisation,
                               const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                               std::uint64_t seed, int repetition) {
  return assembleOutputs(plan, simulateReadings(plant, discretisation, inputs, plan, seed, repetition,
                                                readingSteps(plan)));
}

Eigen::MatrixXd averagedOutputs(const ExperimentPlan& plan, int count, const RepetitionReadings& readingsOf) {
  if (count < 1) throw std::invalid_argument("averagedOutputs: expected at least one repetition");
  Eigen::MatrixXd O = assembleOutputs(plan, readingsOf(0));
  for (int m = 1; m < count; ++m) O += assembleOutputs(plan, readingsOf(m));
  if (count > 1) O /= static_cast<double>(count);  // Theorem 2: the Monte Carlo mean
  return O;
}

Eigen::MatrixXd averagedOutputs(const Plant& plant, const Discretisation& disc,
                                const Eigen::MatrixXd& inputs, const ExperimentPlan& plan,
                                std::uint64_t seed) {
  checkDiscretisation(disc, plan);
  const std::vector<Eigen::Index> read = readingSteps(plan);
  return averagedOutputs(plan, simulatedRepetitions(plan),
                         [&](int m) { return simulateReadings(plant, disc, inputs, plan, seed, m, read); });
}

Eigen::Index experimentBlockRows(const ExperimentPlan& plan, int threads) {
  return experimentBlockRows(plan.experiments(), plan.lastStep() + 1, simulatedRepetitions(plan), threads);
}

Eigen::Index experimentBlockRows(Eigen::Index experiments, Eigen::Index gridPoints, int repetitions, int threads) {
  constexpr Eigen::Index bytes = Eigen::Index{8} << 20;
  const Eigen::Index byMemory =
      std::clamp<Eigen::Index>(bytes / (std::max<Eigen::Index>(gridPoints, 1) * static_cast<Eigen::Index>(sizeof(double))) / 8 * 8, 8, 256);
  // The blocks a repetition needs so that all threads have work: threads / repetitions.
  const Eigen::Index T = std::max(threads, 1), c = std::max(repetitions, 1);
  const Eigen::Index groups = (T + c - 1) / c;
  const Eigen::Index share = (experiments + groups - 1) / groups;
  return std::min(byMemory, std::max<Eigen::Index>(8, (share + 7) / 8 * 8));
}

int repetitionsInFlight(const ExperimentPlan& plan, Eigen::Index blockRows, int threads) {
  const Eigen::Index J = static_cast<Eigen::Index>(plan.sampleSteps.size());
  const Eigen::Index rows = plan.design == Design::per_basis ? std::min<Eigen::Index>(blockRows, plan.experiments()) : plan.shape.size();
  return repetitionsInFlight(simulatedRepetitions(plan), rows * J, threads);
}

int repetitionsInFlight(int repetitions, Eigen::Index outputDoubles, int threads) {
  constexpr Eigen::Index bytes = Eigen::Index{16} << 20;
  const Eigen::Index byMemory = bytes / (std::max<Eigen::Index>(outputDoubles, 1) * static_cast<Eigen::Index>(sizeof(double)));
  const Eigen::Index inFlight = std::max<Eigen::Index>(byMemory, std::max(threads, 1));
  return static_cast<int>(std::max<Eigen::Index>(1, std::min<Eigen::Index>(inFlight, std::max(repetitions, 1))));
}

Eigen::MatrixXd simulatedOutputs(const Plant& plant, const Discretisation& disc, const Reference& training,
                                 const ExperimentPlan& plan, std::uint64_t seed, const ExperimentSchedule& schedule) {
  return std::move(nestedOutputs(plant, disc, training, plan, seed, {plan.repetitions}, schedule).front());
}

std::vector<Eigen::MatrixXd> nestedOutputs(const Plant& plant, const Discretisation& disc, const Reference& training,
                                           const ExperimentPlan& nestPlan, std::uint64_t seed,
                                           const std::vector<int>& repetitions, const ExperimentSchedule& schedule) {
  if (repetitions.empty() || *std::min_element(repetitions.begin(), repetitions.end()) < 1)
    throw std::invalid_argument("nestedOutputs: expected at least one count of repetitions, each at least 1");
  // The nest's experiments are those of its largest M; member k's O is the mean of the first
  // counts[k] of them (repetitions[k], or 1 for every member without a disturbance).
  ExperimentPlan plan = nestPlan;
  plan.repetitions = *std::max_element(repetitions.begin(), repetitions.end());
  checkDiscretisation(disc, plan);
  const std::vector<Eigen::Index> read = readingSteps(plan);
  const std::vector<std::uint64_t> rows = streamRows(plan);
  const int count = simulatedRepetitions(plan);
  std::vector<int> counts;
  for (const int M : repetitions) counts.push_back(plan.disturbance.active() ? M : 1);
  const int threads = schedule.pool != nullptr ? schedule.pool->threads() : 1;
  const bool perBasis = plan.design == Design::per_basis;
  const Eigen::Index experiments = plan.experiments();
  // Per-basis: a block of experiments is a block of rows of O. Shifted: O^m mixes the readings of
  // all 1 + r experiments, which are one block.
  const Eigen::Index blockRows =
      perBasis ? (schedule.blockRows > 0 ? schedule.blockRows : experimentBlockRows(plan, threads)) : experiments;
  const Eigen::Index blocks = (experiments + blockRows - 1) / blockRows;
  const int inFlight = repetitionsInFlight(plan, blockRows, threads);

  const Eigen::Index p = plan.shape.size(), J = static_cast<Eigen::Index>(plan.sampleSteps.size());
  // The running sum O^0 + ... + O^m, which ends as the sum of the largest M; a member of a
  // smaller M keeps a copy of it at its M.
  Eigen::MatrixXd O(p, J);
  std::vector<Eigen::MatrixXd> means(counts.size());
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] < count) means[k].resize(p, J);
  forEach(schedule.pool, static_cast<std::size_t>(blocks), [&](std::size_t b) {
    const Eigen::Index first = static_cast<Eigen::Index>(b) * blockRows;
    const Eigen::Index rowCount = std::min(blockRows, experiments - first);
    const Eigen::MatrixXd inputs = experimentInputs(training, plan, first, rowCount);
    // The rows of O this block gives: its own (per-basis), or all of them (shifted).
    const Eigen::Index firstRow = perBasis ? first : 0, targetRows = perBasis ? rowCount : p;
    Eigen::Block<Eigen::MatrixXd> target = O.middleRows(firstRow, targetRows);
    std::vector<Eigen::MatrixXd> outputs(static_cast<std::size_t>(inFlight));
    for (int m0 = 0; m0 < count; m0 += inFlight) {
      const int n = std::min(inFlight, count - m0);
      forEach(schedule.pool, static_cast<std::size_t>(n), [&](std::size_t i) {
        const int m = m0 + static_cast<int>(i);
        Eigen::MatrixXd readings = simulateRows(plant, disc, inputs, plan, rows.data() + first, seed, m, read);
        outputs[i] = perBasis ? std::move(readings) : assembleOutputs(plan, readings);  // O^m of the block
      });
      // Eq. (32): the O^m added in the order m = 0, 1, ..., as averagedOutputs adds them; the sum
      // of the first M of them is member M's.
      for (int i = 0; i < n; ++i) {
        if (m0 + i == 0) {
          target = outputs[static_cast<std::size_t>(i)];
        } else {
          target += outputs[static_cast<std::size_t>(i)];
        }
        for (std::size_t k = 0; k < counts.size(); ++k)
          if (counts[k] == m0 + i + 1 && counts[k] < count) means[k].middleRows(firstRow, targetRows) = target;
      }
    }
  });
  std::size_t largest = counts.size();
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] == count && largest == counts.size()) largest = k;
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] == count && k != largest) means[k] = O;
  means[largest] = std::move(O);
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] > 1) means[k] /= static_cast<double>(counts[k]);  // Theorem 2: the Monte Carlo mean
  return means;
}

Eigen::RowVectorXd desiredOutputs(const Reference& training, const ExperimentPlan& plan) {
  Eigen::RowVectorXd Od(static_cast<Eigen::Index>(plan.sampleSteps.size()));
  for (Eigen::Index j = 0; j < Od.size(); ++j)  // Eq. (27), at the grid times of the samples
    Od(j) = referenceValue(training, static_cast<double>(plan.sampleSteps[static_cast<std::size_t>(j)]) * plan.step, 0);
  return Od;
}

}  // namespace koopinv
