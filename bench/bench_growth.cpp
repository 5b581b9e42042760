// SPDX-License-Identifier: GPL-3.0-or-later
// How the cost of one case grows: the identification (the experiments and the fit of Eq. (29))
// and the tracking of the paper's Monte Carlo case (Section V.C, 20% disturbances) timed against
// one quantity at a time, from the paper's settings (horizon T = 100 s, 10,001 grid points;
// N = 20, 42 experiments; M = 1; the paper's 4th-order plant):
//
//   T     the horizon: the samples t_j = T/2 + j T/200 (j = 1..100, the paper's at T = 100) and
//         the tracking horizon, 2,001 to 80,001 grid points
//   N     the operator's shifts, 2N + r = 12 to 162 experiments
//   M     the repetitions (Theorem 2), 1 to 20
//   n     the plant's order, 2 to 50: random stable non-minimum-phase plants of relative degree
//         2 (1 for n = 2), below
//
// each identification on 1 and on 2 threads (a WorkPool, as bench_parallel.cpp; every 2-thread
// K is checked against the 1-thread K). The per-step law: the experiments advance as the columns
// of one state matrix, each grid point costs about n^2 multiply-adds per experiment, so time /
// (experiments x M x grid points) should stay flat along T, N and M, and grow as n^2 along n.
// Run:  build/bin/koopinv-bench-growth --benchmark_format=json --benchmark_repetitions=3 > growth.json
//       python3 bench/growth-table.py growth.json        (the tables of docs/performance.md)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "app/study/study_file.h"
#include "core/identification.h"
#include "core/koopman_operator.h"
#include "core/plant.h"
#include "core/random_stream.h"
#include "core/simulation.h"
#include "core/study.h"
#include "core/tracking.h"
#include "core/work_pool.h"

namespace {

using namespace koopinv;

constexpr std::uint64_t kSeed = 1;

/// Uniform on [-1, 1) from the engine's top 53 bits (the same numbers with every standard library).
double symmetricUniform(std::mt19937_64& engine) {
  return 2.0 * static_cast<double>(engine() >> 11) * 0x1.0p-53 - 1.0;
}

/// A random stable non-minimum-phase plant of order n and relative degree r, G = B, x0 = 0, drawn
/// from a fixed seed until analysePlant and checkAssumptions accept it:
///   - poles -a +- i b (a in [0.2, 2], b in [0.1, 3]; one real pole -a when n is odd), as the
///     2 x 2 blocks [-a b; -b -a] of a modal A_m;
///   - B_m uniform in [-1, 1]^n; C_m uniform, then projected orthogonally to B_m, A_m B_m, ...,
///     A_m^(r-2) B_m, so that C A^i B = 0 for i < r - 1 (relative degree r);
///   - a random orthogonal Q makes the matrices dense: A = Q A_m Q^T, B = Q B_m, C = C_m Q^T
///     (poles, zeros and Markov parameters unchanged, the condition of A that of A_m);
///   - C scaled to a DC gain of magnitude 1 (the tracking input stays of the size of y_d).
/// Accepted: the computed relative degree is r, every pole and zero at least 0.05 off the
/// imaginary axis, and at least one zero in the right half plane.
Plant randomPlant(int n, int r) {
  std::mt19937_64 engine(0x9E3779B97F4A7C15ULL ^ static_cast<std::uint64_t>(n));
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * 0.5 * (symmetricUniform(engine) + 1.0); };
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Eigen::MatrixXd Am = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i + 1 < n; i += 2) {
      const double a = uniform(0.2, 2.0), b = uniform(0.1, 3.0);
      Am(i, i) = -a;
      Am(i + 1, i + 1) = -a;
      Am(i, i + 1) = b;
      Am(i + 1, i) = -b;
    }
    if (n % 2 == 1) Am(n - 1, n - 1) = -uniform(0.2, 2.0);
    Eigen::VectorXd Bm(n);
    Eigen::RowVectorXd Cm(n);
    for (int i = 0; i < n; ++i) Bm(i) = symmetricUniform(engine);
    for (int i = 0; i < n; ++i) Cm(i) = symmetricUniform(engine);
    if (r > 1) {
      Eigen::MatrixXd krylov(n, r - 1);
      krylov.col(0) = Bm;
      for (int i = 1; i < r - 1; ++i) krylov.col(i) = Am * krylov.col(i - 1);
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(krylov);
      const Eigen::MatrixXd basis = qr.householderQ() * Eigen::MatrixXd::Identity(n, r - 1);
      Cm -= (basis * (basis.transpose() * Cm.transpose())).transpose();
    }
    Eigen::MatrixXd R(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) R(i, j) = symmetricUniform(engine);
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(R).householderQ();

    Plant plant;
    plant.A = Q * Am * Q.transpose();
    plant.B = Q * Bm;
    plant.C = Cm * Q.transpose();
    plant.G = plant.B;
    plant.x0 = Eigen::VectorXd::Zero(n);
    PlantProperties properties = analysePlant(plant);
    if (!std::isfinite(properties.dcGain) || std::abs(properties.dcGain) < 1e-3) continue;
    plant.C /= std::abs(properties.dcGain);
    properties = analysePlant(plant);
    const AssumptionCheck check = checkAssumptions(properties, r, 0.05);
    if (check.errors.empty() && check.warnings.empty()) return plant;
  }
  throw std::runtime_error("randomPlant: no plant of order " + std::to_string(n) + " accepted");
}

/// The paper's Monte Carlo case (paper-monte-carlo, M = 1) grown to horizon T, N shifts, M
/// repetitions and, for order > 0, a random plant of that order.
CaseSpec grownCase(int horizon, int N, int M, int order) {
  static const CaseSpec base = app::loadStudy(QStringLiteral("paper-monte-carlo")).study.cases.front();
  CaseSpec spec = base;
  const double T = horizon;
  spec.identification.samples = SampleSpec{T / 2 + T / 200, T / 200, 100};
  spec.identification.repetitions = M;
  spec.op.N = N;
  spec.tracking.horizon = T;
  spec.tracking.windowBegin = spec.identification.samples.first;
  spec.tracking.windowEnd = T;
  if (order > 0) {
    spec.relativeDegree = order == 2 ? 1 : 2;
    spec.plant = randomPlant(order, spec.relativeDegree);
  }
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  return spec;
}

/// The arguments of a row: T, N, M, random_n (0: the paper's plant), threads.
struct Row {
  int T, N, M, order, threads;
};

Row rowOf(const benchmark::State& state, bool withThreads) {
  return Row{static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)),
             static_cast<int>(state.range(3)), withThreads ? static_cast<int>(state.range(4)) : 1};
}

/// What bench/growth-table.py reads of a row: its sizes, and experiments x M x grid points.
void setCounters(benchmark::State& state, const Row& row, const CaseSpec& spec, Eigen::Index gridPoints,
                 Eigen::Index experiments, int repetitions) {
  const double points = static_cast<double>(gridPoints);
  state.counters["grid_points"] = points;
  state.counters["N"] = row.N;
  state.counters["experiments"] = static_cast<double>(experiments);
  state.counters["repetitions"] = repetitions;
  state.counters["n"] = static_cast<double>(spec.plant.order());
  state.counters["random_plant"] = row.order > 0 ? 1 : 0;
  state.counters["threads"] = row.threads;
  state.counters["experiment_steps"] = static_cast<double>(experiments) * repetitions * points;
}

/// Identification: the M x (2N + r) experiments (simulatedOutputs, on the pool) and the fit.
void identification(benchmark::State& state) {
  const Row row = rowOf(state, true);
  const CaseSpec spec = grownCase(row.T, row.N, row.M, row.order);
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, plan.hold);
  const Reference& training = trainingReference(spec);
  const auto identify = [&](WorkPool* pool) {
    ExperimentSchedule schedule;
    schedule.pool = pool;
    return identifyOperator(spec, plan, simulatedOutputs(spec.plant, disc, training, plan, kSeed, schedule));
  };
  WorkPool pool(row.threads);
  const Eigen::VectorXd expected = row.threads > 1 ? identify(nullptr).K : Eigen::VectorXd();
  for (auto _ : state) {
    const OperatorFit fit = identify(&pool);
    benchmark::DoNotOptimize(fit.K.data());
    if (row.threads > 1 && std::memcmp(fit.K.data(), expected.data(), sizeof(double) * static_cast<std::size_t>(expected.size())) != 0) {
      state.SkipWithError("K differs from the 1-thread K");
      break;
    }
  }
  setCounters(state, row, spec, plan.lastStep() + 1, plan.experiments(), plan.repetitions);
}

/// Tracking: u = <K, Phi> on the grid (Eq. (9), operatorInputOnGrid) and the simulation of the one
/// tracking experiment with its metrics (trackInput), with the K the case identifies.
void tracking(benchmark::State& state) {
  const Row row = rowOf(state, false);
  const CaseSpec spec = grownCase(row.T, row.N, row.M, row.order);
  const ExperimentPlan plan = experimentPlan(spec);
  const Discretisation disc = discretise(spec.plant, plan.step, spec.simulation.trackWith);
  const Eigen::VectorXd K =
      identifyOperator(spec, plan, simulatedOutputs(spec.plant, disc, trainingReference(spec), plan, kSeed)).K;
  TrackingPlan track;
  track.step = plan.step;
  track.horizonSteps = wholeSteps(spec.tracking.horizon, plan.step);
  track.dtSteps = plan.dtSteps;
  track.windowBegin = wholeSteps(spec.tracking.windowBegin, plan.step);
  track.windowEnd = track.horizonSteps;
  track.sampleSteps = plan.sampleSteps;
  track.disturbance = spec.tracking.disturbance;
  track.divergenceBound = spec.tracking.divergenceBound;
  track.hold = spec.simulation.trackWith;
  const std::uint64_t stream = streamKey(kSeed, Phase::tracking, 0, 0);
  for (auto _ : state) {
    const Tracking result = trackInput(
        spec.plant, disc, spec.reference,
        operatorInputOnGrid(K, spec.reference, plan.shape, plan.step, plan.dtSteps, track.horizonSteps), track, stream);
    benchmark::DoNotOptimize(result.y.data());
    if (result.diverged) {
      state.SkipWithError("the tracking diverged: it would stop early and time less work");
      break;
    }
  }
  setCounters(state, row, spec, track.horizonSteps + 1, 1, 1);
}

/// The sweeps, each from the paper's settings (T 100, N 20, M 1, the paper's plant); the rows of
/// 1 and 2 threads next to each other.
void identificationRows(benchmark::internal::Benchmark* b) {
  b->ArgNames({"T", "N", "M", "random_n", "threads"});
  const auto both = [&](int T, int N, int M, int n) {
    for (const int threads : {1, 2}) b->Args({T, N, M, n, threads});
  };
  for (const int T : {20, 50, 100, 200, 400, 800}) both(T, 20, 1, 0);
  for (const int N : {5, 10, 40, 80}) both(100, N, 1, 0);
  for (const int M : {2, 5, 10, 20}) both(100, 20, M, 0);
  for (const int n : {2, 3, 4, 6, 8, 12, 16, 24, 32, 40, 50}) both(100, 20, 1, n);
}

void trackingRows(benchmark::internal::Benchmark* b) {
  b->ArgNames({"T", "N", "M", "random_n"});
  for (const int T : {20, 50, 100, 200, 400, 800}) b->Args({T, 20, 1, 0});
  for (const int N : {5, 10, 40, 80}) b->Args({100, N, 1, 0});
  for (const int n : {2, 3, 4, 6, 8, 12, 16, 24, 32, 40, 50}) b->Args({100, 20, 1, n});
}

BENCHMARK(identification)->Apply(identificationRows)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(tracking)->Apply(trackingRows)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
