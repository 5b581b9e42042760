// SPDX-License-Identifier: GPL-3.0-or-later
// The step loop of simulateBatch on every instruction set this machine runs (simulation.h):
// each gives the bytes of a plain statement of the header's sums, one experiment at a time and
// one step at a time, for batches that fill the vector blocks and batches that do not (the
// overlapping last block), every hold, every disturbance, variates held over several steps, and
// divergence. The bytes may not depend on the path: runs stored on one machine are compared
// with runs computed on another.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/random_stream.h"
#include "core/simulation.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

/// The batch simulated experiment by experiment, in the order of simulation.h's sums: the
/// reference every path must reproduce bit for bit.
BatchResult referenceBatch(const Plant& plant, const Discretisation& d, const BatchRequest& r) {
  const Eigen::MatrixXd& U = *r.inputs;
  const Eigen::Index m = U.rows(), n = plant.order(), R = static_cast<Eigen::Index>(r.recordAt.size());
  const Disturbance& dist = r.disturbance;
  const Eigen::Index hold = dist.active() ? wholeSteps(dist.hold, d.step) : 1;
  const Eigen::VectorXd drive = d.Phi * d.inputNext + d.inputNow;  // d = Phi Gr + (Gz - Gr)
  const double f = plant.C.dot(d.inputNext);                        // f = C Gr
  BatchResult result;
  result.measured.resize(m, R);
  result.clean.resize(m, R);
  Eigen::Index divergedAt = std::numeric_limits<Eigen::Index>::max();
  for (Eigen::Index j = 0; j < m; ++j) {
    const std::uint64_t key = dist.active() ? r.streams[static_cast<std::size_t>(j)] : 0;
    std::vector<double> x(static_cast<std::size_t>(n)), next(static_cast<std::size_t>(n));
    for (Eigen::Index l = 0; l < n; ++l) x[static_cast<std::size_t>(l)] = plant.x0(l) - d.inputNext(l) * U(j, 0);
    Eigen::Index recorded = 0;
    for (Eigen::Index k = 0; k <= r.steps; ++k) {
      const double u = U(j, k);
      double y = f * u;
      for (Eigen::Index l = 0; l < n; ++l) y = y + plant.C(l) * x[static_cast<std::size_t>(l)];
      double measured = y;
      const std::uint64_t draw = static_cast<std::uint64_t>(k / hold);
      if (dist.h != 0.0) measured = measured + (dist.h * std::abs(y)) * uniformVariate(key, Channel::measurement, draw);
      if (std::isfinite(r.divergenceBound) && (!std::isfinite(measured) || !std::isfinite(u) ||
                                               std::abs(u) > r.divergenceBound || std::abs(measured) > r.divergenceBound)) {
        divergedAt = std::min(divergedAt, k);
        break;
      }
      if (recorded < R && r.recordAt[static_cast<std::size_t>(recorded)] == k) {
        result.measured(j, recorded) = measured;
        result.clean(j, recorded) = y;
        ++recorded;
      }
      if (k == r.steps) break;
      const double w = dist.w * (std::abs(u) * uniformVariate(key, Channel::process, draw));
      for (Eigen::Index i = 0; i < n; ++i) {
        double acc = drive(i) * u;
        if (dist.w != 0.0) acc = acc + d.disturbance(i) * w;
        for (Eigen::Index l = 0; l < n; ++l) acc = acc + d.Phi(i, l) * x[static_cast<std::size_t>(l)];
        next[static_cast<std::size_t>(i)] = acc;
      }
      std::swap(x, next);
    }
  }
  if (divergedAt != std::numeric_limits<Eigen::Index>::max()) {
    result.diverged = true;
    result.divergedAt = divergedAt;
  }
  return result;
}

/// Byte equality of the recorded outputs before the divergence (after it they are undefined).
::testing::AssertionResult sameResult(const BatchResult& a, const BatchResult& b, const std::vector<Eigen::Index>& recordAt) {
  if (a.diverged != b.diverged || a.divergedAt != b.divergedAt)
    return ::testing::AssertionFailure() << "diverged " << a.diverged << " at " << a.divergedAt << " vs " << b.diverged
                                         << " at " << b.divergedAt;
  if (a.measured.rows() != b.measured.rows() || a.measured.cols() != b.measured.cols())
    return ::testing::AssertionFailure() << "sizes differ";
  for (Eigen::Index c = 0; c < a.measured.cols(); ++c) {
    if (a.diverged && recordAt[static_cast<std::size_t>(c)] >= a.divergedAt) break;
    for (Eigen::Index j = 0; j < a.measured.rows(); ++j)
      if (std::memcmp(&a.measured(j, c), &b.measured(j, c), sizeof(double)) != 0 ||
          std::memcmp(&a.clean(j, c), &b.clean(j, c), sizeof(double)) != 0)
        return ::testing::AssertionFailure() << "experiment " << j << ", reading " << c << ": " << a.measured(j, c)
                                             << " (clean " << a.clean(j, c) << ") vs " << b.measured(j, c) << " (clean "
                                             << b.clean(j, c) << ")";
  }
  return ::testing::AssertionSuccess();
}

/// Deterministic inputs: sums of sines of different frequency per experiment, some of them
/// large, so that the sums are not trivially exact.
Eigen::MatrixXd testInputs(Eigen::Index m, Eigen::Index columns) {
  Eigen::MatrixXd U(m, columns);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index k = 0; k < columns; ++k)
      U(j, k) = std::sin(0.013 * static_cast<double>((j + 1) * k)) + 0.3 * std::cos(0.7 * static_cast<double>(k + j)) +
                (j % 5 == 4 ? 1e3 : 0.0);
  return U;
}

Plant firstOrderPlant() {
  Plant p;
  p.A = Eigen::MatrixXd::Constant(1, 1, -0.8);
  p.B = Eigen::VectorXd::Constant(1, 1.5);
  p.C = Eigen::RowVectorXd::Constant(1, -2.0);
  p.G = Eigen::VectorXd::Constant(1, 0.5);
  p.x0 = Eigen::VectorXd::Constant(1, 0.25);
  return p;
}

/// A stable plant of order n with full matrices and a non-zero start.
Plant fullPlant(Eigen::Index n) {
  Plant p;
  p.A.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index l = 0; l < n; ++l) p.A(i, l) = i == l ? -1.0 - 0.3 * static_cast<double>(i) : 0.1 * std::sin(static_cast<double>(3 * i + l));
  p.B.resize(n);
  p.C.resize(n);
  p.G.resize(n);
  p.x0.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.B(i) = std::cos(static_cast<double>(i));
    p.C(i) = 1.0 - 0.25 * static_cast<double>(i);
    p.G(i) = i % 2 == 0 ? 1.0 : -0.5;
    p.x0(i) = 0.1 * static_cast<double>(i);
  }
  return p;
}

TEST(SimulationPaths, SupportedSetsStartWithTheBaseline) {
  const std::vector<InstructionSet> sets = supportedInstructionSets();
  ASSERT_FALSE(sets.empty());
  EXPECT_EQ(sets.front(), InstructionSet::sse2);
  for (const InstructionSet set : sets) std::cout << "[          ] runs " << instructionSetName(set) << "\n";
}

TEST(SimulationPaths, EveryPathGivesTheBytesOfTheExperimentByExperimentSums) {
  const std::vector<Disturbance> disturbances = {
      Disturbance{}, Disturbance{0.2, 0.0, 0.01}, Disturbance{0.0, 0.1, 0.01}, Disturbance{0.05, 0.05, 0.01},
      Disturbance{0.3, 0.2, 0.03}};  // the last held over 3 steps
  const Eigen::Index steps = 160;
  int compared = 0;
  // Orders 1, 4 and 7 take loops unrolled when compiling; 10, 12 and 13 the loops of an order
  // known at run time (four components at a time, and the two or one left).
  for (const Plant& plant : {testing::paperPlant(), firstOrderPlant(), fullPlant(7), fullPlant(10), fullPlant(12), fullPlant(13)}) {
    for (const Hold hold : {Hold::foh, Hold::zoh, Hold::partition}) {
      const Discretisation disc = discretise(plant, 0.01, hold);
      for (const Eigen::Index m : {1, 2, 3, 5, 8, 15, 16, 17, 33, 42, 100}) {
        const Eigen::MatrixXd U = testInputs(m, steps + 3);
        for (std::size_t d = 0; d < disturbances.size(); ++d) {
          BatchRequest request;
          request.inputs = &U;
          request.steps = steps;
          request.recordAt = {0, 1, 2, 37, 63, 64, 65, 100, 127, 159, 160};
          request.disturbance = disturbances[d];
          request.divergenceBound = std::numeric_limits<double>::infinity();
          for (Eigen::Index j = 0; j < m; ++j)
            request.streams.push_back(streamKey(7, Phase::identification, 2, static_cast<std::uint64_t>(j)));
          const BatchResult expected = referenceBatch(plant, disc, request);
          for (const InstructionSet set : supportedInstructionSets()) {
            request.instructionSet = set;
            EXPECT_TRUE(sameResult(simulateBatch(plant, disc, request), expected, request.recordAt))
                << instructionSetName(set) << ", order " << plant.order() << ", " << holdName(hold) << ", " << m
                << " experiments, disturbance " << d;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GE(compared, 4 * 3 * 11 * 5);
}

TEST(SimulationPaths, EveryPathDivergesWhereTheSumsDo) {
  const Plant plant = testing::paperPlant();
  const Discretisation disc = discretise(plant, 0.01, Hold::foh);
  for (const Eigen::Index m : {1, 3, 16, 42}) {
    Eigen::MatrixXd U = testInputs(m, 400);
    for (const double bound : {500.0, 1e6}) {
      for (const bool noisy : {false, true}) {
        if (bound == 1e6) U(m - 1, 250) = std::numeric_limits<double>::quiet_NaN();  // a bad input, last experiment
        BatchRequest request;
        request.inputs = &U;
        request.steps = 399;
        for (Eigen::Index k = 0; k <= 399; k += 7) request.recordAt.push_back(k);
        if (noisy) request.disturbance = Disturbance{0.4, 0.3, 0.02};
        for (Eigen::Index j = 0; j < m; ++j) request.streams.push_back(streamKey(3, Phase::tracking, 0, static_cast<std::uint64_t>(j)));
        request.divergenceBound = bound;
        const BatchResult expected = referenceBatch(plant, disc, request);
        // Either bound stops some batch: 500 the response to the inputs near 1e3, 1e6 the NaN at 250.
        if (m >= 5 || bound == 1e6) {
          EXPECT_TRUE(expected.diverged) << m << " experiments, bound " << bound;
        }
        for (const InstructionSet set : supportedInstructionSets()) {
          request.instructionSet = set;
          EXPECT_TRUE(sameResult(simulateBatch(plant, disc, request), expected, request.recordAt))
              << instructionSetName(set) << ", " << m << " experiments, bound " << bound << (noisy ? ", noisy" : "");
        }
      }
    }
  }
}

}  // namespace
}  // namespace koopinv
