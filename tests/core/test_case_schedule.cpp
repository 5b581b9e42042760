// SPDX-License-Identifier: GPL-3.0-or-later
// How a case is spread over threads and memory changes no number (identification.h, study.h):
// the inputs of a block of experiments are the rows of all the inputs, Eq. (9) in chunks of grid
// points is Eq. (9) with the whole basis, the averaged outputs simulated in blocks on a pool are
// averagedOutputs of all the inputs on one thread, and runCase gives the same bytes with pools of
// 1, 2 and 3 threads and any block size, and the same bytes as the whole-matrix computation.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification.h"
#include "core/koopman_operator.h"
#include "core/study.h"
#include "core/work_pool.h"
#include "fixed_matrix.h"
#include "paper_plant.h"

namespace koopinv {
namespace {

using testing::sameBits;

/// Byte equality, so that also the sign of a zero and the payload of a NaN must agree.
bool sameBytes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// The paper's case with 5% disturbances in identification and tracking and M = 3.
CaseSpec noisyCase() {
  CaseSpec spec = testing::paperCase();
  spec.identification.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.tracking.disturbance = Disturbance{0.05, 0.05, 0.01};
  spec.identification.repetitions = 3;
  return spec;
}

TEST(CaseSchedule, BasisRowsAreRowsOfTheBasis) {
  const OperatorShape shape{5, 0.3, 3};  // 13 rows: 10 shifts, 3 derivatives
  for (const Reference& reference :
       {Reference::multisine({{1.0, 0.7, 0.2}, {0.3, 2.1, -1.0}}), Reference::smoothStep(-1.0, 2.0, 0.5, 2.5, 3)}) {
    const Eigen::MatrixXd whole = basisOnGrid(reference, shape, 0.1, 3, -4, 40);
    for (Eigen::Index first = 0; first < shape.size(); ++first)
      for (Eigen::Index count = 1; first + count <= shape.size(); ++count)
        EXPECT_TRUE(sameBytes(basisRowsOnGrid(reference, shape, 0.1, 3, first, count, -4, 40),
                              whole.middleRows(first, count)))
            << "rows " << first << " + " << count;
  }
  EXPECT_THROW(basisRowsOnGrid(Reference::sine(1, 1, 0), shape, 0.1, 3, 10, 4, 0, 5), std::invalid_argument);
}

TEST(CaseSchedule, BlockInputsAreRowsOfTheInputs) {
  CaseSpec spec = testing::paperCase();
  for (const Design design : {Design::per_basis, Design::shifted}) {
    spec.identification.design = design;
    const ExperimentPlan plan = experimentPlan(spec);
    const Eigen::MatrixXd whole = experimentInputs(spec.reference, plan);
    for (Eigen::Index first = 0; first < plan.experiments(); first += 3) {
      const Eigen::Index count = std::min<Eigen::Index>(5, plan.experiments() - first);
      EXPECT_TRUE(sameBytes(experimentInputs(spec.reference, plan, first, count), whole.middleRows(first, count)));
    }
  }
}

TEST(CaseSchedule, OperatorInputInChunksIsOperatorInputOfTheWholeBasis) {
  const Reference reference = Reference::multisine({{1.0, 0.1, 0.0}, {0.2, 1.7, 0.4}});
  // 42 rows (the paper's), and 4003 rows, where Eigen's kernel takes another path for long rows.
  for (const OperatorShape shape : {OperatorShape{20, 0.5, 2}, OperatorShape{2000, 0.02, 3}}) {
    const Eigen::Index dtSteps = wholeSteps(shape.dt, 0.01);
    const Eigen::Index last = shape.N > 100 ? 301 : 2000;
    const Eigen::VectorXd K = testing::fixedMatrix(shape.size(), 1, 7);
    const Eigen::RowVectorXd whole = operatorInput(K, basisOnGrid(reference, shape, 0.01, dtSteps, last));
    for (const Eigen::Index chunk : {0, 1, 2, 3, 7, 8, 13, 64, 300, 301, 5000})
      EXPECT_TRUE(sameBytes(operatorInputOnGrid(K, reference, shape, 0.01, dtSteps, last, chunk), whole))
          << shape.size() << " rows, chunks of " << chunk;
  }
}

TEST(CaseSchedule, SimulatedOutputsAreAveragedOutputsForEveryPoolAndBlock) {
  CaseSpec spec = noisyCase();
  spec.identification.samples = SampleSpec{20.5, 0.5, 40};  // shorter experiments: a faster test
  for (const Design design : {Design::per_basis, Design::shifted}) {
    for (const DerivativeSource derivatives : {DerivativeSource::experiments, DerivativeSource::finite_difference}) {
      if (design == Design::per_basis && derivatives == DerivativeSource::finite_difference) continue;
      spec.identification.design = design;
      spec.identification.derivatives = derivatives;
      const ExperimentPlan plan = experimentPlan(spec);
      const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
      const Eigen::MatrixXd expected =
          averagedOutputs(spec.plant, disc, experimentInputs(spec.reference, plan), plan, 11);
      for (const int threads : {0, 1, 2, 3}) {
        WorkPool pool(threads > 0 ? threads : 1);
        for (const Eigen::Index blockRows : {0, 1, 5, 8, 64}) {
          ExperimentSchedule schedule;
          schedule.pool = threads > 0 ? &pool : nullptr;
          schedule.blockRows = blockRows;
          EXPECT_TRUE(sameBytes(simulatedOutputs(spec.plant, disc, spec.reference, plan, 11, schedule), expected))
              << designName(design) << ", " << threads << " threads, blocks of " << blockRows;
        }
      }
    }
  }
}

TEST(CaseSchedule, BlockRowsFollowMemoryAndThreads) {
  ExperimentPlan plan = experimentPlan(testing::paperCase());  // 42 experiments of 10,001 steps
  EXPECT_EQ(experimentBlockRows(plan, 1), 48);                 // one block
  EXPECT_EQ(experimentBlockRows(plan, 2), 24);                 // one block per thread
  EXPECT_EQ(experimentBlockRows(plan, 64), 8);
  // With as many repetitions as threads, the repetitions keep the threads busy: one block.
  const ExperimentPlan noisy = experimentPlan(noisyCase());  // M = 3
  EXPECT_EQ(experimentBlockRows(noisy, 2), 48);
  EXPECT_EQ(experimentBlockRows(noisy, 3), 48);
  EXPECT_EQ(experimentBlockRows(noisy, 6), 24);
  plan.shape.N = 10000;  // 20,002 experiments: the inputs of a block stay near 8 MB
  EXPECT_EQ(experimentBlockRows(plan, 2), 104);
  plan.sampleSteps.back() = 100;  // short experiments: at most 256 together
  EXPECT_EQ(experimentBlockRows(plan, 2), 256);
  // O^m of a block is small: all M = 3 repetitions at once, whatever the threads.
  for (const int threads : {1, 2, 3}) EXPECT_EQ(repetitionsInFlight(experimentPlan(noisyCase()), 24, threads), 3);
  EXPECT_EQ(repetitionsInFlight(experimentPlan(testing::paperCase()), 48, 3), 1);  // no disturbance: one
  EXPECT_EQ(repetitionsInFlight(1000, 24 * 100, 2), 873);       // 16 MB of O^m
  EXPECT_EQ(repetitionsInFlight(1000, 20002 * 1000, 2), 2);     // large O^m: one per thread
  EXPECT_EQ(repetitionsInFlight(1000, 20002 * 1000, 1), 1);
}

/// The whole-matrix computation runCase did before it ran in blocks: all the experiments'
/// inputs, averagedOutputs on one thread, and the whole basis for Eq. (9).
CaseResult wholeMatrixCase(const CaseSpec& spec, std::uint64_t seed) {
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  CaseResult result;
  result.fit = identifyOperator(spec, plan, averagedOutputs(spec.plant, disc, experimentInputs(spec.reference, plan), plan, seed));
  TrackingPlan tracking;
  tracking.step = plan.step;
  tracking.horizonSteps = wholeSteps(spec.tracking.horizon, plan.step);
  tracking.dtSteps = plan.dtSteps;
  tracking.windowBegin = wholeSteps(spec.tracking.windowBegin, plan.step);
  tracking.windowEnd = wholeSteps(spec.tracking.windowEnd, plan.step);
  tracking.sampleSteps = plan.sampleSteps;
  tracking.disturbance = spec.tracking.disturbance;
  tracking.divergenceBound = spec.tracking.divergenceBound;
  tracking.hold = spec.simulation.trackWith;
  const Eigen::MatrixXd basis = basisOnGrid(spec.reference, plan.shape, plan.step, plan.dtSteps, tracking.horizonSteps);
  result.tracking = trackReference(spec.plant, disc, spec.reference, basis, result.fit.K, tracking,
                                   streamKey(seed, Phase::tracking, 0, 0));
  return result;
}

::testing::AssertionResult sameEntry(const CaseResult& a, const CaseResult& b) {
  if (!sameBytes(a.fit.K, b.fit.K)) return ::testing::AssertionFailure() << "K differs: " << sameBits(a.fit.K, b.fit.K).message();
  if (!sameBytes(a.fit.singularValues, b.fit.singularValues)) return ::testing::AssertionFailure() << "singular values differ";
  if (a.fit.rank != b.fit.rank || !(a.fit.residual == b.fit.residual)) return ::testing::AssertionFailure() << "rank or residual differs";
  for (const SeriesField& series : kTrackingSeries)
    if (!sameBytes(a.tracking.*series.values, b.tracking.*series.values))
      return ::testing::AssertionFailure() << "series " << series.name << " differs";
  if (!a.tracking.metrics || !b.tracking.metrics) return ::testing::AssertionFailure() << "no metrics";
  for (const MetricField& metric : kTrackingMetrics)
    if (std::memcmp(&(*a.tracking.metrics.*metric.value), &(*b.tracking.metrics.*metric.value), sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "metric " << metric.name << " differs";
  return ::testing::AssertionSuccess();
}

TEST(CaseSchedule, RunCaseIsTheSameForEveryPoolAndBlockSize) {
  const CaseSpec spec = noisyCase();
  const CaseResult expected = wholeMatrixCase(spec, 5);
  ASSERT_TRUE(sameEntry(runCase(spec, 5).front(), expected));  // no pool: on the caller
  for (const int threads : {1, 2, 3}) {
    WorkPool pool(threads);
    EXPECT_TRUE(sameEntry(runCase(spec, 5, &pool).front(), expected)) << threads << " threads";
    for (const Eigen::Index blockRows : {1, 7, 16}) {
      CaseOptions options;
      options.pool = &pool;
      options.blockRows = blockRows;
      options.inputChunk = 3 * blockRows;
      EXPECT_TRUE(sameEntry(runCase(spec, 5, options).front(), expected)) << threads << " threads, blocks of " << blockRows;
    }
  }
}

TEST(CaseSchedule, TestReferencesInParallelKeepTheirOrder) {
  CaseSpec spec = noisyCase();
  spec.identification.repetitions = 2;
  spec.tracking.references = {TestReference{"slow sine", Reference::sine(0.5, 0.05, 0.3), 60.0, 95.0},
                              TestReference{"fast sine", Reference::sine(1.0, 0.2, 0.0), 55.0, 100.0},
                              TestReference{"step", Reference::smoothStep(0.0, 1.0, 40.0, 60.0, 2), 60.0, 100.0}};
  const std::vector<CaseResult> alone = runCase(spec, 2);
  WorkPool pool(3);
  const std::vector<CaseResult> pooled = runCase(spec, 2, &pool);
  ASSERT_EQ(alone.size(), 3u);
  ASSERT_EQ(pooled.size(), 3u);
  for (std::size_t q = 0; q < alone.size(); ++q) {
    EXPECT_EQ(alone[q].label, pooled[q].label);
    EXPECT_TRUE(sameEntry(alone[q], pooled[q])) << alone[q].label;
  }
}

TEST(CaseSchedule, ACancelledPoolStopsTheCase) {
  WorkPool pool(2);
  pool.cancel();
  EXPECT_THROW(runCase(noisyCase(), 1, &pool), Cancelled);
}

}  // namespace
}  // namespace koopinv
