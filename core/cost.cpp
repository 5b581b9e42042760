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

}  // namespace

CaseCost estimateCaseCost(const CaseSpec& spec, int threads) {
  const std::vector<std::string> problems = gridProblems(spec);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const double step = spec.simulation.step;
  const IdentificationSpec& id = spec.identification;
  const double T = std::max(1, threads);
  const double N = spec.op.N, r = spec.relativeDegree, p = 2.0 * N + r;
  const double n = static_cast<double>(spec.plant.order());
  const double s = static_cast<double>(wholeSteps(spec.op.dt, step));
  const double J = std::max(0, id.samples.count);
  const double H = static_cast<double>(wholeSteps(spec.tracking.horizon, step)) + 1.0;
  const double Q = spec.tracking.references.empty() ? 1.0 : static_cast<double>(spec.tracking.references.size());
  const bool koopman = spec.method == Method::koopman;
  const bool perBasis = id.design == Design::per_basis;
  const bool differences = !perBasis && id.derivatives == DerivativeSource::finite_difference;

  // The experiments (identification.h): E experiments of L grid points, c repetitions simulated.
  const double lastSample = J > 0 ? static_cast<double>(wholeSteps(id.samples.last(), step)) : 0.0;
  const double reach = std::floor((r + 1.0) / 2.0);
  const double last = perBasis ? lastSample
                               : std::max(lastSample + (N - 1.0) * s, differences ? lastSample + reach : 0.0);
  const double L = last + 1.0;
  const double E = perBasis ? p : (differences ? 1.0 : 1.0 + r);
  const double c = id.disturbance.active() ? std::max(1, id.repetitions) : 1.0;
  const double R = perBasis ? J : std::min(L, J * (2.0 * N + (differences ? 2.0 * reach + 1.0 : 0.0)));
  const double b = perBasis ? static_cast<double>(experimentBlockRows(static_cast<Eigen::Index>(E), static_cast<Eigen::Index>(L),
                                                                      static_cast<int>(c), static_cast<int>(T)))
                            : E;
  const double B = std::ceil(E / b);
  const double F = repetitionsInFlight(static_cast<int>(c), static_cast<Eigen::Index>((perBasis ? b : p) * J),
                                       static_cast<int>(T));
  const double active = std::min(T, B);
  const double q = std::min(p, J), a = std::max(p, J);
  const double chunk = static_cast<double>(operatorInputChunk(OperatorShape{spec.op.N, spec.op.dt, spec.relativeDegree}));

  CaseCost cost;
  std::vector<Term> terms;
  double identificationPeak = 0.0, fitPeak = 0.0;
  if (koopman) {
    cost.experiments = static_cast<std::int64_t>(std::max(1, id.repetitions)) * static_cast<std::int64_t>(E);
    const double O = p * J;
    // A block in flight: its inputs, the transient that generates them (y_d on the block's
    // shifted grid, or all of the shifted design's input rows before the block is cut), its O^m.
    const double generation = perBasis ? L + b * s + (r + 1.0) * L : (r + 1.0) * L;
    const double slot = perBasis ? b * J : p * J + E * R;
    const double block = b * L + generation + F * slot;
    const double simulation = 2.0 * b * R + 2.0 * b * n + 3.0 * b + R;
    identificationPeak = O + active * block + std::min(T, B * F) * simulation;
    // Eq. (29): O, the SVD's copy, its Householder vectors and U (thin), small square factors.
    double svd = 4.0 * a * q + 4.0 * q * q + 2.0 * a;
    if (id.regularisation.ridge) {
      svd += 2.0 * a * q;                                                // the kept U and V
      if (id.regularisation.choice == LambdaChoice::holdout) svd += a * q;  // the fitting split
    }
    fitPeak = O + svd;
    const char* grid = perBasis || lastSample >= (N - 1.0) * s ? "identification.samples.count" : "operator.N";
    terms.push_back(term(c * E * L,
                         {{E, kPaperExperiments, perBasis ? "operator.N" : "relative_degree"},
                          {c, 1.0, "identification.repetitions"},
                          {L, kPaperGrid, grid}},
                         count(c * E) + " experiments x " + count(L) + " steps"));
    terms.push_back(term(std::max(identificationPeak - O, 0.0),
                         {{L, kPaperGrid, grid}},
                         count(active * b) + " experiments x " + count(L) + " steps in flight (blocks of " + count(b) + ")"));
    terms.push_back(term(fitPeak, {{p, kPaperExperiments, "operator.N"}, {J, kPaperSamples, "identification.samples.count"}},
                         "O of " + count(p) + " x " + count(J) + " doubles and its SVD"));
  }

  // Tracking, min(T, Q) references at once: Eq. (9) from y_d on the shifted grid and a chunk of
  // Phi (koopman), or the inverse's sweep (baselines); the input, t, y_d, the simulation's input
  // copy, recorded grid indices and its two outputs, and the entry's five series.
  const double inFlight = std::min(T, Q);
  const double series = 8.0 * H;
  const double basis = koopman ? H + 2.0 * N * s + p * (chunk + 1.0) + (r + 1.0) * chunk : (r + 3.0) * H;
  const double trackingPeak = inFlight * (series + basis) + (koopman ? 2.0 * p : 0.0);
  terms.push_back(term(inFlight * series + Q * 6.0 * H,
                       {{H, kPaperGrid, "tracking.horizon"}, {Q, 1.0, "tracking.references"}},
                       count(Q) + (Q == 1.0 ? " test reference x " : " test references x ") + count(H) + " grid points"));
  if (koopman)
    terms.push_back(term(inFlight * basis, {{N, 20.0, "operator.N"}, {H, kPaperGrid, "tracking.horizon"}},
                         "Phi of " + count(p) + " basis functions, y_d on " + count(H + 2.0 * N * s) + " grid points"));

  // Results: per entry the five series, K and the singular values (copied into every entry), the
  // ridge path, and the labels.
  const double kept = koopman ? p + q + (id.regularisation.ridge ? 4.0 * kPathPoints : 0.0) : 0.0;
  cost.resultBytes = bytes(Q * (5.0 * H + kept)) + static_cast<std::int64_t>(Q) * 512;
  cost.workingBytes = bytes(std::max({identificationPeak, fitPeak, trackingPeak}));
  // The database: the series blobs, K and the singular values as float64 blobs, five metric rows,
  // five series rows and the case row, with SQLite's record overhead.
  cost.storedBytes = bytes(Q * (5.0 * H + (koopman ? p + q : 0.0))) + static_cast<std::int64_t>(Q) * (5 * 48 + 5 * 48 + 512);
  cost.storedSeriesBytes = bytes(Q * 5.0 * H);
  cost.experimentSteps = static_cast<std::int64_t>((koopman ? c * E * L : 0.0) + Q * H);

  const Term& largest = *std::max_element(terms.begin(), terms.end(),
                                          [](const Term& x, const Term& y) { return x.doubles < y.doubles; });
  cost.field = largest.field;
  cost.driver = largest.driver;
  return cost;
}

}  // namespace koopinv
