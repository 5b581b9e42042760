// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_views.h
/// What the figures and pages of a report show of its runs: views of stored entries (case,
/// test reference), and the choice of which entries a report draws and lists. Everything is
/// computed from the stored results (report_model.h); nothing recomputes a study.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QString>
#include <QStringList>

#include "core/study.h"
#include "reports/base/report_model.h"

namespace koopinv::reports {

/// One stored case as the figures see it. `result` is read only and outlives the view.
struct CaseView {
  QString study;
  std::int64_t runId = 0;
  std::uint64_t seed = 0;
  QString label;
  const CaseResult* result = nullptr;
  double windowBegin = 0.0, windowEnd = 0.0;
  int N = 0;
  double dt = 0.0;
  int repetitions = 1;  ///< M
};

/// The cases of one Monte Carlo figure: `curves` from one run (one per M), and `spread` the same
/// cases over several seeds (may be empty).
struct MonteCarloView {
  std::vector<CaseView> curves;
  std::vector<CaseView> spread;
};

/// A sweep over the operator's N and dt (Theorem 1): the error of each grid point.
struct SweepView {
  CaseView first;                 ///< for the caption
  std::vector<int> N;             ///< increasing
  std::vector<double> dt;         ///< increasing
  Eigen::MatrixXd error;          ///< dt.size() x N.size(); NaN where a point diverged or is missing
  QString metric;                 ///< e.g. "max |y - y_d|"
};

/// The sweep of a run whose cases vary N and dt, or nothing.
std::optional<SweepView> sweepOf(const std::vector<CaseView>& cases);

/// The entries of one run on one test reference, one per case, in the run's order.
struct ReferenceView {
  QString reference;              ///< the test reference's label
  std::vector<CaseView> entries;  ///< labelled by their case (CaseResult::caseLabel)
  std::vector<int> colours;       ///< per entry, the case's position among the run's cases
};

/// Per test reference of a run's entries (in the order they first appear), the entries on it
/// whose series were kept; empty when no entry carries a test reference.
std::vector<ReferenceView> referenceViewsOf(const std::vector<CaseView>& entries);

/// One noise level of a sweep over the repetitions M: the error of each M over the seeds.
struct RepetitionLevel {
  QString label;                           ///< the case part of the labels ("5%" of "5% M=1")
  std::vector<int> M;                      ///< increasing
  std::vector<std::vector<double>> error;  ///< per M, one per run that did not diverge
  std::vector<double> median;              ///< per M; NaN when every run diverged
  std::vector<double> lower, upper;        ///< per M, the quartiles; NaN when every run diverged
  int diverged = 0;                        ///< entries left out, over all M
  std::vector<std::vector<CaseView>> entries;  ///< per M, the entry of every run, diverged ones too
};

/// Theorem 2 over noise levels: a study whose cases are labelled "<level> M=<M>" (or
/// "<level> repetitions=<M>", as a sweep over identification.repetitions names them), over
/// every run of the study.
struct RepetitionSweepView {
  CaseView first;  ///< for the caption
  int runs = 0;    ///< the seeds
  QString metric;  ///< what is plotted, with the metric's name
  std::vector<RepetitionLevel> levels;  ///< in the order of the study
};

/// The repetition sweep of `cases` (every case of every run of one study), or nothing when a
/// label is not of that form or no level has two values of M. The error is clean_rms_error.
std::optional<RepetitionSweepView> repetitionSweepOf(const std::vector<CaseView>& cases);

/// The least-squares slope of log median error against log M (Theorem 2: -1/2); NaN with fewer
/// than two finite medians.
double repetitionSlope(const RepetitionLevel& level);

/// The q-quantile of `values` (not empty), linearly interpolated between order statistics: the
/// medians and quartiles over seeds of the figures and tables.
double quantile(std::vector<double> values, double q);

/// "paper-disturbed, run 12 (seed 1)"
QString runCaption(const CaseView& view);

/// Two significant digits, in powers of ten outside 0.01 to 999: "1.3e-4", "0.082", "12"; the
/// numbers of legends and tables.
QString shortNumber(double value);

// ---- The entries of a report's runs

/// Entry i of `run` as the figures see it.
CaseView caseView(const ReportRun& run, std::size_t i);

/// max |y_d| over an entry's stored series (1 when none is stored): the scale of its error bound.
double maxAbsDesired(const CaseResult& r);

/// Where y_d starts to move in an entry's stored series: the grid time t_(k-1) before the first
/// value y_d(t_k) that differs from y_d(t_0) (bit for bit; the values before are y_d(t_0)
/// exactly). Nothing when y_d moves from the first step on (a sine), never moves, or was not
/// stored. The input a non-minimum-phase inverse applies before it is the preview.
std::optional<double> referenceStart(const Tracking& tracking);

/// A study whose cases differ in the number of Monte Carlo repetitions M.
bool isMonteCarlo(const ReportRun& run);

/// Whether an entry's tracking series were stored (store_series keeps them for some cases only).
bool hasSeries(const CaseResult& r);

/// Runs with this many cases (sweeps) list only the cases whose series were kept.
inline constexpr std::size_t kMostListedCases = 40;

/// Whether `run` has more than kMostListedCases entries.
bool listedCases(const ReportRun& run);

/// A run whose entries carry test references (tracking.references): its figures and tables go
/// per reference and per case rather than per entry.
bool hasTestReferences(const ReportRun& run);

/// A run with more identified cases than this draws the identification of kRepresentativeCases.
inline constexpr std::size_t kMostIdentificationFigures = 8;

/// How many cases a run with many identified cases draws.
inline constexpr std::size_t kRepresentativeCases = 4;

/// The entries of a run with an identification to draw: every listed case with a K, once per
/// case for a run with test references (K is the same in every entry of a case).
std::vector<std::size_t> identifiedEntries(const ReportRun& run);

/// The identified entries whose identification is drawn: all of them, or when there are more
/// than kMostIdentificationFigures, kRepresentativeCases evenly spaced in the study's order (the
/// first, the last and between: for a sweep over noise levels and M, low noise at small M to
/// high noise at large M).
std::vector<std::size_t> drawnIdentifications(const ReportRun& run);

/// The label of entry i as its identification is named: the case's for a run with test references.
QString identifiedLabel(const ReportRun& run, std::size_t i);

/// Every entry of a run, as the figures see them.
std::vector<CaseView> runCases(const ReportRun& run);

/// Every entry of every run of `study`, as the figures see them.
std::vector<CaseView> studyCases(const Report& report, const QString& study);

/// The runs of `study` in the report.
std::vector<const ReportRun*> studyRuns(const Report& report, const QString& study);

/// The entries of one case of a run: one per test reference, in the run's order.
struct CaseEntries {
  QString label;                      ///< the case's label
  std::vector<std::size_t> entries;   ///< indices into the run's specs and results
};

/// The cases of a run, each with its entries, in the run's order.
std::vector<CaseEntries> casesOf(const ReportRun& run);

/// The labels of a run's test references, in order; empty without test references.
QStringList referencesOf(const ReportRun& run);

}  // namespace koopinv::reports
