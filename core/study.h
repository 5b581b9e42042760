// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file study.h
/// A study as plain data, and the computation of one case: identification (Eqs. (25)-(29),
/// Theorem 2) followed by tracking (Eq. (9)). The field names are those of the study file
/// (README, "Study files"); app/ reads and validates the file, core computes.
///
///     study = name, seed, cases
///     case  = plant, relative_degree, reference, operator {N, dt}, simulation {step,
///             identify_with, track_with}, identification {samples, repetitions, disturbance,
///             rank_threshold}, tracking {horizon, divergence_bound, disturbance, window}
///
///     runCase(case, seed):
///         O   = averagedOutputs(...)            // M repetitions of 2N + r experiments
///         fit = fitOperator(O, O_d, threshold)  // Eq. (29)
///         trk = trackReference(K, ...)          // Eq. (9), metrics on the window

#include <cstdint>
#include <string>
#include <vector>

#include "core/identification.h"
#include "core/plant.h"
#include "core/reference.h"
#include "core/simulation.h"
#include "core/tracking.h"

namespace koopinv {

struct OperatorSpec {
  int N = 20;
  double dt = 0.5;
};

struct SimulationSpec {
  double step = 0.01;
  Hold identify_with = Hold::foh;
  Hold track_with = Hold::foh;
};

struct SampleSpec {
  double first = 0.0;
  double step = 0.0;
  int count = 0;

  double time(int j) const { return first + j * step; }  ///< t_(j+1), j 0-based
  double last() const { return time(count - 1); }
};

struct IdentificationSpec {
  SampleSpec samples;
  int repetitions = 1;  ///< M
  Disturbance disturbance;
  double rank_threshold = 1e-8;
};

struct TrackingSpec {
  double horizon = 0.0;
  double divergence_bound = 1e6;  ///< times max |y_d|
  Disturbance disturbance;
  double window_begin = 0.0, window_end = 0.0;
};

/// One fully resolved case: the study with the case's overrides merged in.
struct CaseSpec {
  std::string label;
  Plant plant;
  int relative_degree = 0;
  Reference reference;
  OperatorSpec op;
  SimulationSpec simulation;
  IdentificationSpec identification;
  TrackingSpec tracking;
};

struct Study {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  std::vector<CaseSpec> cases;
};

enum class CaseStatus { ok, diverged };

/// The outcome of one case. Plain value.
struct CaseResult {
  std::string label;
  std::string method = "koopman";
  CaseStatus status = CaseStatus::ok;
  OperatorFit fit;
  Tracking tracking;
  int experiments = 0;  ///< plant experiments the identification took (M (2N + r))
};

/// Validates the grid relations of a case: dt, the hold of an active disturbance, the sample
/// times and the horizon lie on the simulation grid (within 1e-9 relative of a whole number of
/// steps: they are rejected, not rounded); the window holds at least one grid point. Metrics use
/// the grid points inside the window. Returns one message per violated relation, naming the
/// study-file field; empty when the case can run.
std::vector<std::string> gridProblems(const CaseSpec& spec);

/// The identification experiments of a case: its operator, grid, samples, repetitions,
/// disturbance and method. Requires gridProblems(spec) to be empty.
ExperimentPlan experimentPlan(const CaseSpec& spec);

/// Identification then tracking. Throws std::invalid_argument when gridProblems is not empty.
CaseResult runCase(const CaseSpec& spec, std::uint64_t seed);

}  // namespace koopinv
