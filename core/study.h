// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file study.h
/// A study as plain data, and the computation of one case: identification (Eqs. (25)-(29),
/// Theorem 2) followed by tracking (Eq. (9)). The field names are those of the study file
/// (docs/study-files.md); app/ reads and validates the file, core computes.
///
///     study = name, seed, cases
///     case  = method, plant, relative_degree, reference, operator {N, dt}, simulation {step,
///             identify_with, track_with}, identification {reference, design, settle,
///             derivatives, samples, repetitions, disturbance, rank_threshold,
///             regularisation}, tracking {horizon, divergence_bound, disturbance, window,
///             references [{label, reference, window}]}
///
///     runCase(case, seed):                      // one entry per test reference (runNest:
///                                               //   cases that differ only in M share O's
///                                               //   repetitions, nestedOutputs)
///         if method is koopman:
///             O   = simulatedOutputs(...)       // M repetitions of the design's experiments,
///                                               //   driven by the training reference, in
///                                               //   blocks on the pool (identification.h)
///             fit = identifyOperator(case, O)   // O_d (Eq. (27)), then Eq. (29) (operator_fit.h)
///                                               //   or the ridge fit (regularisation.h)
///         for each test reference q:
///             u   = <K, Phi_q> (Eq. (9), Phi in chunks of grid points: operatorInputOnGrid),
///                   or the stable / causal inverse (model_inverse.h)
///             trk = trackInput(u, ...)          // stream (seed, tracking, 0, q), metrics on
///                                               //   the reference's window
///
/// The training reference defaults to the case's `reference`; the test references default to
/// that reference with the tracking window (one entry, labelled by the case alone). With test
/// references, entry q is labelled "<case> / <label_q>".

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/identification.h"
#include "core/plant.h"
#include "core/reference.h"
#include "core/regularisation.h"
#include "core/simulation.h"
#include "core/tracking.h"
#include "core/warning.h"
#include "core/work_pool.h"

namespace koopinv {

struct OperatorSpec {
  int N = 20;
  double dt = 0.5;
};

struct SimulationSpec {
  double step = 0.01;
  Hold identifyWith = Hold::foh;
  Hold trackWith = Hold::foh;
};

struct SampleSpec {
  double first = 0.0;
  double step = 0.0;
  int count = 0;

  double time(int j) const { return first + j * step; }  ///< t_(j+1), j 0-based
  double last() const { return time(count - 1); }
};

struct IdentificationSpec {
  /// The training reference whose basis functions (or itself, shifted design) drive the
  /// experiments; absent: the case's reference.
  std::optional<Reference> reference;
  Design design = Design::per_basis;
  double settle = 0.0;  ///< shifted design: the length of the start transient, seconds
  DerivativeSource derivatives = DerivativeSource::experiments;
  SampleSpec samples;
  int repetitions = 1;  ///< M
  Disturbance disturbance;
  double rankThreshold = 1e-8;
  RegularisationSpec regularisation;
};

/// A reference the identified operator is tested on, with its evaluation window.
struct TestReference {
  std::string label;
  Reference reference;
  double windowBegin = 0.0, windowEnd = 0.0;
};

struct TrackingSpec {
  double horizon = 0.0;
  double divergenceBound = 1e6;  ///< times max |y_d|
  Disturbance disturbance;
  double windowBegin = 0.0, windowEnd = 0.0;
  /// The test references; empty: the case's reference on [window_begin, window_end].
  std::vector<TestReference> references;
};

/// How a case computes its input: the data-driven operator, or a model-based baseline that
/// reads A, B, C (for comparison only; no identification).
enum class Method { koopman, stable_inverse, causal_inverse };

/// The study-file names: "koopman", "stable-inverse", "causal-inverse".
const char* methodName(Method method);

/// One fully resolved case: the study with the case's overrides merged in.
struct CaseSpec {
  std::string label;
  Method method = Method::koopman;
  Plant plant;
  int relativeDegree = 0;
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
  /// The seeds of one invocation when none is asked for: one run per seed (a study of spreads
  /// over seeds, such as noise-sweep); empty: {seed}.
  std::vector<std::uint64_t> seeds;
  std::vector<CaseSpec> cases;
};

/// ok and diverged are tracking outcomes; identified: K was identified from measurements and
/// nothing was tracked (koopinv identify).
enum class CaseStatus { ok, diverged, identified };

/// The names used in the output and the database: "ok", "diverged", "identified".
const char* statusName(CaseStatus status);

/// The training reference of a case: identification.reference, else the case's reference.
const Reference& trainingReference(const CaseSpec& spec);

/// The test references of a case, resolved: tracking.references, else one unlabelled entry
/// with the case's reference and window.
std::vector<TestReference> testReferences(const CaseSpec& spec);

/// The label of entry q: the case's label, or "<case> / <reference>" for a labelled test
/// reference.
std::string entryLabel(const CaseSpec& spec, const TestReference& test);

/// The case as seen by entry q alone: its test reference as the case's reference and window,
/// no other test references, labelled by entryLabel. What a report needs beside the entry's
/// result.
CaseSpec entrySpec(const CaseSpec& spec, std::size_t q);

/// The outcome of one entry (case, test reference). Plain value. K is repeated in every entry
/// of a case; it is empty for a baseline, whose rank and singular values are then undefined.
struct CaseResult {
  std::string label;      ///< entryLabel
  std::string caseLabel;  ///< the case's label
  std::string reference;  ///< the test reference's label, empty for the default
  Method method = Method::koopman;
  Design design = Design::per_basis;
  CaseStatus status = CaseStatus::ok;
  OperatorFit fit;
  Tracking tracking;
  int experiments = 0;  ///< plant experiments the identification took (M per repetition count)
  std::vector<Warning> warnings;  ///< the case's and this entry's (diagnostics.h), in that order
};

/// Validates the grid relations of a case: dt, the hold of an active disturbance, the sample
/// times and the horizon lie on the simulation grid (within 1e-9 relative of a whole number of
/// steps: they are rejected, not rounded); the window holds at least one grid point. Metrics use
/// the grid points inside the window. Returns one message per violated relation, naming the
/// study-file field; empty when the case can run. Every test reference's window must hold a grid
/// point. The shifted design needs t_1 - N dt >= identification.settle.
std::vector<std::string> gridProblems(const CaseSpec& spec);

/// The identification experiments of a case: its operator, grid, samples, repetitions,
/// disturbance and method. Requires gridProblems(spec) to be empty.
ExperimentPlan experimentPlan(const CaseSpec& spec);

/// K of a case from the averaged outputs O of its experiments (averagedOutputs, simulated or
/// measured): O_d from the training reference at the plan's sample times (Eq. (27)), then the
/// ridge fit when identification.regularisation asks for it, else Eq. (29), with the case's rank
/// threshold. `plan` is experimentPlan(spec).
OperatorFit identifyOperator(const CaseSpec& spec, const ExperimentPlan& plan, const Eigen::Ref<const Eigen::MatrixXd>& O);

/// How runCase spreads a case over threads and memory. The numbers do not depend on it.
struct CaseOptions {
  WorkPool* pool = nullptr;        ///< nullptr: everything on the caller
  Eigen::Index blockRows = 0;      ///< per-basis experiments simulated together (ExperimentSchedule)
  Eigen::Index inputChunk = 0;     ///< grid points of Phi formed at a time for Eq. (9) (operatorInputOnGrid)
};

/// Whether two cases identify from the same experiments but for their count M (Theorem 2), so
/// that one simulation of the larger M serves both (nestedOutputs): both use the koopman method,
/// and the plant, the training reference, operator.N and dt, relative_degree, simulation.step
/// and identify_with, and identification.design, derivatives, samples and disturbance are the
/// same, compared bit for bit. Everything else may differ: repetitions, what is done with O
/// (rank_threshold, regularisation) and the tracking.
bool sameExperiments(const CaseSpec& a, const CaseSpec& b);

/// The nests of `cases[indices]` (indices in increasing order): the classes of sameExperiments,
/// each in increasing index order, ordered by their first case. A baseline, or a case whose
/// experiments no other case shares, is a nest of one.
std::vector<std::vector<std::size_t>> caseNests(const std::vector<CaseSpec>& cases,
                                                const std::vector<std::size_t>& indices);

/// Identification then tracking of every test reference: one entry per test reference, in
/// order. The experiments run in blocks on the pool (simulatedOutputs), the test references are
/// tracked in parallel; every number is the same with any pool and any block size. Throws
/// std::invalid_argument when gridProblems is not empty; Cancelled when the pool was cancelled.
std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, WorkPool* pool = nullptr);
std::vector<CaseResult> runCase(const CaseSpec& spec, std::uint64_t seed, const CaseOptions& options);

/// runCase of every case of a nest (caseNests), the largest M simulated once:
///
///     O_k = nestedOutputs(..., {M of each member k})    // the running means (identification.h)
///     for each member k, in parallel on the pool:
///         fit_k = identifyOperator(case_k, O_k), then the tracking of runCase
///
/// Entry k is runCase(cases[nest[k]], seed) bit for bit, with any pool. Throws
/// std::invalid_argument when a member has gridProblems or the cases are not one nest.
std::vector<std::vector<CaseResult>> runNest(const std::vector<CaseSpec>& cases, const std::vector<std::size_t>& nest,
                                             std::uint64_t seed, const CaseOptions& options = {});

}  // namespace koopinv
