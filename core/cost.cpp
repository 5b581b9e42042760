// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/cost.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/identification.h"
#include "core/koopman_operator.h"

namespace koopinv {
namespace {

/// A factor of a term, its value in the paper's nominal case, and the field that sets it.
struct Factor {
  double value;
  double paper;
  const char* field;
};

/// One term of the estimate, in doubles, with the field of its factor furthest above the paper.
struct Term {
  double doubles = 0.0;
  std::string field;
  std::string driver;
};

Term term(double doubles, std::initializer_list<Factor> factors, std::string driver) {
  Term t;
  t.doubles = doubles;
  double largest = -std::numeric_limits<double>::infinity();
  for (const Factor& f : factors) {
    const double ratio = f.value / f.paper;
    if (ratio > largest) {
      largest = ratio;
      t.field = f.field;
    }
  }
  t.driver = std::move(driver);
  return t;
}

std::string count(double value) { return std::to_string(static_cast<long long>(value)); }

std::int64_t bytes(double doubles) {
  const double b = doubles * static_cast<double>(sizeof(double));
  return b >= 9.2e18 ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(std::ceil(b));
}

// The paper's nominal case (Section V.A): 42 experiments of 10,001 grid points, M = 1, J = 100,
// one test reference over 10,001 grid points.
constexpr double kPaperExperiments = 42.0, kPaperGrid = 10001.0, kPaperSamples = 100.0;

/// The sizes of a case (cost.h's symbols) on a pool of T threads, with c repetitions simulated.
struct Sizes {
  double T, N, r, p, n, s, J, H, Q, L, E, c, R, b, B, F, active, q, a, chunk, lastSample;
  bool koopman, perBasis;
};

Sizes sizesOf(const CaseSpec& spec, int threads, int repetitions) {
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const double step = spec.simulation.step;
  const IdentificationSpec& id = spec.identification;
  Sizes z{};
  z.T = std::max(1, threads);
  z.N = spec.op.N;
  z.r = spec.relativeDegree;
  z.p = 2.0 * z.N + z.r;
  z.n = static_cast<double>(spec.plant.order());
  z.s = static_cast<double>(wholeSteps(spec.op.dt, step));
  z.J = std::max(0, id.samples.count);
  z.H = static_cast<double>(wholeSteps(spec.tracking.horizon, step)) + 1.0;
  z.Q = spec.tracking.references.empty() ? 1.0 : static_cast<double>(spec.tracking.references.size());
  z.koopman = spec.method == Method::koopman;
  z.perBasis = id.design == Design::per_basis;
  const bool differences = !z.perBasis && id.derivatives == DerivativeSource::finite_difference;

  // The experiments (identification.h): E experiments of L grid points, c repetitions simulated.
  z.lastSample = z.J > 0 ? static_cast<double>(wholeSteps(id.samples.last(), step)) : 0.0;
  const double reach = std::floor((z.r + 1.0) / 2.0);
  const double last = z.perBasis ? z.lastSample
                                 : std::max(z.lastSample + (z.N - 1.0) * z.s, differences ? z.lastSample + reach : 0.0);
  z.L = last + 1.0;
  z.E = z.perBasis ? z.p : (differences ? 1.0 : 1.0 + z.r);
  z.c = id.disturbance.active() ? std::max(1, repetitions) : 1.0;
  z.R = z.perBasis ? z.J : std::min(z.L, z.J * (2.0 * z.N + (differences ? 2.0 * reach + 1.0 : 0.0)));
  z.b = z.perBasis ? static_cast<double>(experimentBlockRows(static_cast<Eigen::Index>(z.E), static_cast<Eigen::Index>(z.L),
                                                             static_cast<int>(z.c), static_cast<int>(z.T)))
                   : z.E;
  z.B = std::ceil(z.E / z.b);
  z.F = repetitionsInFlight(static_cast<int>(z.c), static_cast<Eigen::Index>((z.perBasis ? z.b : z.p) * z.J),
                            static_cast<int>(z.T));
  z.active = std::min(z.T, z.B);
  z.q = std::min(z.p, z.J);
  z.a = std::max(z.p, z.J);
  z.chunk = static_cast<double>(operatorInputChunk(OperatorShape{spec.op.N, spec.op.dt, spec.relativeDegree}));
  return z;
}

/// The grid-length field of the experiments.
const char* gridField(const Sizes& z) {
  return z.perBasis || z.lastSample >= (z.N - 1.0) * z.s ? "identification.samples.count" : "operator.N";
}

/// The simulation of the experiments, c E L grid points, and the memory of identification with
/// `held` matrices of p x J (O and the nest's other means): the blocks in flight with their
/// inputs, the transient that generates them (y_d on the block's shifted grid, or all of the
/// shifted design's input rows before the block is cut), their O^m and the simulateBatch buffers.
double identificationPeak(const Sizes& z, double held, std::vector<Term>& terms) {
  const double O = z.p * z.J;
  const double generation = z.perBasis ? z.L + z.b * z.s + (z.r + 1.0) * z.L : (z.r + 1.0) * z.L;
  const double slot = z.perBasis ? z.b * z.J : z.p * z.J + z.E * z.R;
  const double block = z.b * z.L + generation + z.F * slot;
  const double simulation = 2.0 * z.b * z.R + 2.0 * z.b * z.n + 3.0 * z.b + z.R;
  const double peak = held * O + z.active * block + std::min(z.T, z.B * z.F) * simulation;
  terms.push_back(term(z.c * z.E * z.L,
                       {{z.E, kPaperExperiments, z.perBasis ? "operator.N" : "relative_degree"},
                        {z.c, 1.0, "identification.repetitions"},
                        {z.L, kPaperGrid, gridField(z)}},
                       count(z.c * z.E) + " experiments x " + count(z.L) + " steps"));
  terms.push_back(term(std::max(peak - held * O, 0.0), {{z.L, kPaperGrid, gridField(z)}},
                       count(z.active * z.b) + " experiments x " + count(z.L) + " steps in flight (blocks of " +
                           count(z.b) + ")"));
  return peak;
}

/// What a case does after O, and what it keeps: the fit and tracking peaks (in doubles), its
/// results and its stored bytes, and their terms.
struct Finish {
  double peak = 0.0;  ///< max(fit, tracking) with the case's threads
  std::int64_t resultBytes = 0, storedBytes = 0, storedSeriesBytes = 0;
};

Finish finishOf(const CaseSpec& spec, const Sizes& z, std::vector<Term>& terms) {
  const IdentificationSpec& id = spec.identification;
  Finish f;
  double fitPeak = 0.0;
  if (z.koopman) {
    // Eq. (29): O, the SVD's copy, its Householder vectors and U (thin), small square factors.
    double svd = 4.0 * z.a * z.q + 4.0 * z.q * z.q + 2.0 * z.a;
    if (id.regularisation.ridge) {
      svd += 2.0 * z.a * z.q;                                                // the kept U and V
      if (id.regularisation.choice == LambdaChoice::holdout) svd += z.a * z.q;  // the fitting split
    }
    fitPeak = z.p * z.J + svd;
    terms.push_back(term(fitPeak, {{z.p, kPaperExperiments, "operator.N"}, {z.J, kPaperSamples, "identification.samples.count"}},
                         "O of " + count(z.p) + " x " + count(z.J) + " doubles and its SVD"));
  }
  // Tracking, min(T, Q) references at once: Eq. (9) from y_d on the shifted grid and a chunk of
  // Phi (koopman), or the inverse's sweep (baselines); the input, t, y_d, the simulation's input
  // copy, recorded grid indices and its two outputs, and the entry's five series.
  const double inFlight = std::min(z.T, z.Q);
  const double series = 8.0 * z.H;
  const double basis = z.koopman ? z.H + 2.0 * z.N * z.s + z.p * (z.chunk + 1.0) + (z.r + 1.0) * z.chunk : (z.r + 3.0) * z.H;
  const double trackingPeak = inFlight * (series + basis) + (z.koopman ? 2.0 * z.p : 0.0);
  terms.push_back(term(inFlight * series + z.Q * 6.0 * z.H,
                       {{z.H, kPaperGrid, "tracking.horizon"}, {z.Q, 1.0, "tracking.references"}},
                       count(z.Q) + (z.Q == 1.0 ? " test reference x " : " test references x ") + count(z.H) + " grid points"));
  if (z.koopman)
    terms.push_back(term(inFlight * basis, {{z.N, 20.0, "operator.N"}, {z.H, kPaperGrid, "tracking.horizon"}},
                         "Phi of " + count(z.p) + " basis functions, y_d on " + count(z.H + 2.0 * z.N * z.s) + " grid points"));
  f.peak = std::max(fitPeak, trackingPeak);

  // Results: per entry the five series, K and the singular values (copied into every entry), the
  // ridge path, and the labels.
  const double kept = z.koopman ? z.p + z.q + (id.regularisation.ridge ? 4.0 * kPathPoints : 0.0) : 0.0;
  f.resultBytes = bytes(z.Q * (5.0 * z.H + kept)) + static_cast<std::int64_t>(z.Q) * 512;
  // The database: the series blobs, K and the singular values as float64 blobs, five metric rows,
  // five series rows and the case row, with SQLite's record overhead.
  f.storedBytes = bytes(z.Q * (5.0 * z.H + (z.koopman ? z.p + z.q : 0.0))) + static_cast<std::int64_t>(z.Q) * (5 * 48 + 5 * 48 + 512);
  f.storedSeriesBytes = bytes(z.Q * 5.0 * z.H);
  return f;
}

/// The cost of runNest of `members` (one nest; a case alone is a nest of one).
CaseCost membersCost(const std::vector<const CaseSpec*>& members, int threads) {
  // The nest simulates the experiments of its largest M once (nestedOutputs).
  const CaseSpec* lead = members.front();
  for (const CaseSpec* spec : members)
    if (spec->identification.repetitions > lead->identification.repetitions) lead = spec;
  const Sizes shared = sizesOf(*lead, threads, lead->identification.repetitions);
  const double k = static_cast<double>(members.size());

  CaseCost cost;
  std::vector<Term> terms;
  // Identification holds the running sum and one mean per member of a smaller M.
  const double identification = shared.koopman ? identificationPeak(shared, k, terms) : 0.0;
  if (shared.koopman)
    cost.experiments = static_cast<std::int64_t>(std::max(1, lead->identification.repetitions)) * static_cast<std::int64_t>(shared.E);
  // The members' fits and tracking, min(T, k) at once, each at most at its own peak, while the
  // means of the others wait.
  double finish = 0.0, steps = shared.koopman ? shared.c * shared.E * shared.L : 0.0;
  for (const CaseSpec* spec : members) {
    const Sizes z = sizesOf(*spec, threads, spec->identification.repetitions);
    const Finish f = finishOf(*spec, z, terms);
    finish = std::max(finish, f.peak);
    cost.resultBytes += f.resultBytes;
    cost.storedBytes += f.storedBytes;
    cost.storedSeriesBytes += f.storedSeriesBytes;
    steps += z.Q * z.H;
  }
  const double after = (k - 1.0) * shared.p * shared.J * (shared.koopman ? 1.0 : 0.0) + std::min(shared.T, k) * finish;
  cost.workingBytes = bytes(std::max(identification, after));
  cost.experimentSteps = static_cast<std::int64_t>(steps);

  const Term& largest = *std::max_element(terms.begin(), terms.end(),
                                          [](const Term& x, const Term& y) { return x.doubles < y.doubles; });
  cost.field = largest.field;
  cost.driver = largest.driver;
  return cost;
}

}  // namespace

CaseCost estimateCaseCost(const CaseSpec& spec, int threads) { return membersCost({&spec}, threads); }

CaseCost estimateNestCost(const std::vector<CaseSpec>& cases, const std::vector<std::size_t>& nest, int threads) {
  if (nest.empty()) throw std::invalid_argument("estimateNestCost: expected at least one case");
  std::vector<const CaseSpec*> members;
  for (const std::size_t c : nest) {
    if (c >= cases.size()) throw std::invalid_argument("estimateNestCost: a case index lies outside the cases");
    members.push_back(&cases[c]);
    if (members.size() > 1 && !sameExperiments(*members.front(), *members.back()))
      throw std::invalid_argument("estimateNestCost: the cases are not one nest (sameExperiments)");
  }
  return membersCost(members, threads);
}

}  // namespace koopinv
