// SPDX-License-Identifier: GPL-3.0-or-later
// How a case is spread over threads and memory changes no number (identification.h, study.h):
// the inputs of a block of experiments are the rows of all the inputs, Eq. (9) in chunks of grid
// points is Eq. (9) with the whole basis, the averaged outputs simulated in blocks on a pool are
// averagedOutputs of all the inputs on one thread, and runCase gives the same bytes with pools of
// 1, 2 and 3 threads and any block size, and the same bytes as the whole-matrix computation.
// Cases that differ only in M form a nest, computed from one simulation of the largest M: every
// member's O and every entry are the bytes of the case computed alone.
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
  EXPECT_THROW(runNest({noisyCase()}, {0}, 1, CaseOptions{&pool}), Cancelled);
}

TEST(CaseNest, EachMeanIsTheSimulatedOutputsOfItsM) {
  CaseSpec spec = noisyCase();
  spec.identification.samples = SampleSpec{20.5, 0.5, 40};  // shorter experiments: a faster test
  // Unordered, repeated, and M = 1 (no division): each is the case with that M alone.
  const std::vector<int> counts{5, 1, 3, 5, 2};
  for (const Design design : {Design::per_basis, Design::shifted}) {
    spec.identification.design = design;
    for (const Disturbance& disturbance : {Disturbance{0.2, 0.2, 0.01}, Disturbance{}}) {
      spec.identification.disturbance = disturbance;
      const ExperimentPlan plan = experimentPlan(spec);
      const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
      std::vector<Eigen::MatrixXd> alone;
      for (const int M : counts) {
        ExperimentPlan single = plan;
        single.repetitions = M;
        alone.push_back(averagedOutputs(spec.plant, disc, experimentInputs(spec.reference, single), single, 11));
      }
      for (const int threads : {0, 1, 2, 3}) {
        WorkPool pool(threads > 0 ? threads : 1);
        for (const Eigen::Index blockRows : {0, 5, 64}) {
          ExperimentSchedule schedule;
          schedule.pool = threads > 0 ? &pool : nullptr;
          schedule.blockRows = blockRows;
          const std::vector<Eigen::MatrixXd> nested = nestedOutputs(spec.plant, disc, spec.reference, plan, 11, counts, schedule);
          ASSERT_EQ(nested.size(), counts.size());
          for (std::size_t k = 0; k < counts.size(); ++k)
            EXPECT_TRUE(sameBytes(nested[k], alone[k])) << designName(design) << ", M = " << counts[k] << ", "
                                                         << (disturbance.active() ? "noisy, " : "noise-free, ") << threads
                                                         << " threads, blocks of " << blockRows;
        }
      }
      // The repetitions are nested: M = 2 is not M = 5 (the test can tell them apart).
      if (disturbance.active()) {
        EXPECT_FALSE(sameBytes(alone[0], alone[4]));
      }
    }
  }
  EXPECT_THROW(nestedOutputs(spec.plant, discretise(spec.plant, 0.01, Hold::foh), spec.reference, experimentPlan(spec), 1, {}),
               std::invalid_argument);
  EXPECT_THROW(nestedOutputs(spec.plant, discretise(spec.plant, 0.01, Hold::foh), spec.reference, experimentPlan(spec), 1, {2, 0}),
               std::invalid_argument);
}

/// noise-sweep's cases at one level (assets/studies/noise-sweep.json): the paper's plant, 20%
/// disturbances in identification, M = 1, 2, 5, 10, with shorter experiments.
std::vector<CaseSpec> sweptRepetitions() {
  std::vector<CaseSpec> cases;
  for (const int M : {1, 2, 5, 10}) {
    CaseSpec spec = testing::paperCase();
    spec.identification.samples = SampleSpec{20.5, 0.5, 40};
    spec.tracking.horizon = 40.0;
    spec.tracking.windowBegin = 20.5;
    spec.tracking.windowEnd = 40.0;
    spec.identification.disturbance = Disturbance{0.2, 0.2, 0.01};
    spec.identification.repetitions = M;
    spec.label = "20% repetitions=" + std::to_string(M);
    cases.push_back(spec);
  }
  return cases;
}

TEST(CaseNest, EveryEntryIsTheCaseComputedAlone) {
  std::vector<CaseSpec> cases = sweptRepetitions();
  // What a case does with O and its tracking may differ within a nest.
  cases[1].identification.rankThreshold = 1e-4;
  cases[2].identification.regularisation = RegularisationSpec{true, LambdaChoice::gcv, 0.0, 5};
  cases[3].tracking.disturbance = Disturbance{0.05, 0.05, 0.01};
  cases[3].tracking.references = {TestReference{"slow", Reference::sine(0.5, 0.05, 0.3), 25.0, 40.0},
                                  TestReference{"step", Reference::smoothStep(0.0, 1.0, 10.0, 20.0, 2), 20.0, 40.0}};
  const std::vector<std::size_t> nest{0, 1, 2, 3};
  ASSERT_EQ(caseNests(cases, nest), std::vector<std::vector<std::size_t>>{nest});
  std::vector<std::vector<CaseResult>> alone;
  for (const CaseSpec& spec : cases) alone.push_back(runCase(spec, 7));
  for (const int threads : {0, 1, 2, 3}) {
    WorkPool pool(threads > 0 ? threads : 1);
    const std::vector<std::vector<CaseResult>> nested = runNest(cases, nest, 7, CaseOptions{threads > 0 ? &pool : nullptr});
    ASSERT_EQ(nested.size(), cases.size());
    for (std::size_t k = 0; k < cases.size(); ++k) {
      ASSERT_EQ(nested[k].size(), alone[k].size());
      for (std::size_t q = 0; q < alone[k].size(); ++q) {
        EXPECT_EQ(nested[k][q].label, alone[k][q].label);
        EXPECT_EQ(nested[k][q].experiments, alone[k][q].experiments);  // M x 42: what the case asks for
        EXPECT_TRUE(sameEntry(nested[k][q], alone[k][q])) << alone[k][q].label << ", " << threads << " threads";
      }
    }
  }
  EXPECT_EQ(alone[3].front().experiments, 420);
  // Members in any order give the same entries.
  const std::vector<std::vector<CaseResult>> reordered = runNest(cases, {3, 0, 2}, 7);
  EXPECT_TRUE(sameEntry(reordered[0].front(), alone[3].front()));
  EXPECT_TRUE(sameEntry(reordered[1].front(), alone[0].front()));
  EXPECT_TRUE(sameEntry(reordered[2].front(), alone[2].front()));
}

TEST(CaseNest, NestsAreTheCasesThatShareTheirExperiments) {
  std::vector<CaseSpec> cases = sweptRepetitions();  // 0-3: one level, M = 1, 2, 5, 10
  for (CaseSpec spec : sweptRepetitions()) {           // 4-7: another level
    spec.identification.disturbance.w = 0.4;
    spec.label.replace(0, 3, "40%");
    cases.push_back(spec);
  }
  CaseSpec baseline = cases[0];  // 8: a baseline identifies nothing: alone
  baseline.method = Method::stable_inverse;
  cases.push_back(baseline);
  cases.push_back(cases[2]);  // 9: the first level again, M = 5 twice
  cases.back().label = "again";
  EXPECT_EQ(caseNests(cases, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}),
            (std::vector<std::vector<std::size_t>>{{0, 1, 2, 3, 9}, {4, 5, 6, 7}, {8}}));
  // A subset (a shard's cases) nests among itself.
  EXPECT_EQ(caseNests(cases, {1, 5, 8, 9}), (std::vector<std::vector<std::size_t>>{{1, 9}, {5}, {8}}));

  // Every field that changes the experiments separates two cases, compared bit for bit.
  const CaseSpec& base = cases[0];
  EXPECT_TRUE(sameExperiments(base, cases[3]));
  std::vector<CaseSpec> differing(12, base);
  differing[0].plant.A(3, 0) = -1.0000000000000002;
  differing[1].plant.x0(0) = -0.0;  // a zero of the other sign
  differing[2].reference = Reference::sine(1.0, 0.1, 1e-300);
  differing[3].identification.reference = Reference::sine(1.0, 0.2, 0.0);
  differing[4].op.N = 19;
  differing[5].op.dt = 0.25;
  differing[6].simulation.identifyWith = Hold::zoh;
  differing[7].identification.design = Design::shifted;
  differing[8].identification.samples.count = 39;
  differing[9].identification.disturbance.h = 0.1;
  differing[10].identification.disturbance.hold = 0.02;
  differing[11].method = Method::causal_inverse;
  for (std::size_t i = 0; i < differing.size(); ++i) {
    EXPECT_FALSE(sameExperiments(base, differing[i])) << i;
    EXPECT_FALSE(sameExperiments(differing[i], base)) << i;
  }
  // What is done with O and the tracking do not.
  CaseSpec same = base;
  same.identification.repetitions = 100;
  same.identification.rankThreshold = 1e-3;
  same.simulation.trackWith = Hold::zoh;
  same.tracking.horizon = 30.0;
  same.label = "other";
  EXPECT_TRUE(sameExperiments(base, same));
  // runNest refuses cases that are not one nest, naming them.
  try {
    runNest(cases, {0, 4}, 1);
    ADD_FAILURE() << "runNest accepted two levels as one nest";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'20% repetitions=1' and '40% repetitions=1'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace koopinv
