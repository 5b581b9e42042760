// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_pages_beyond.h
/// The pages of report.pdf for the studies beyond the paper's, as HTML for the report's text
/// document (internal to reports/; report.cpp lays them out). Drawn from the stored runs only:
///
/// | page | for | shows |
/// |---|---|---|
/// | methodsSection         | a run with test references | per case: method, design, experiments, lambda, rank; per test reference max abs(C x - y_d) beside the stable inverse's (the floor) |
/// | designsSection         | a run with shifted-design cases | each against the per-basis case with the same training: experiments, relative difference of the stored K, ratio of the errors, the verdict under noise |
/// | repetitionSweepSection | a sweep over M (repetitionSweepOf) | per noise level the median error at the smallest and largest M, their ratio and the fitted slope, against 1/sqrt(M) |
/// | repetitionTablesSection | a sweep over M over several runs, in place of the tables of every entry | per noise level a table: per M the median over the runs of the identification's numbers and of the tracking errors |
///
/// A run's results and specs are per entry (case, test reference), the entries of a case next
/// to each other (report.h).

#include <cstddef>
#include <vector>

#include <QString>
#include <QStringList>

#include "reports/figures.h"
#include "reports/report.h"

namespace koopinv::reports::pages {

/// The report's table style.
inline constexpr const char* kTableStyle = "border-collapse: collapse;";

/// `text` escaped for HTML.
QString esc(const QString& text);

/// `value` with `digits` significant digits, "n/a" when not finite.
QString number(double value, int digits = 4);

/// The entries of one case of a run: one per test reference, in the run's order.
struct CaseEntries {
  QString label;                      ///< the case's label
  std::vector<std::size_t> entries;   ///< indices into the run's specs and results
};

std::vector<CaseEntries> casesOf(const ReportRun& run);

/// The labels of a run's test references, in order; empty without test references.
QStringList referencesOf(const ReportRun& run);

QString methodsSection(const ReportRun& run);
/// Empty when the run has no shifted-design case.
QString designsSection(const ReportRun& run);
QString repetitionSweepSection(const RepetitionSweepView& view);
QString repetitionTablesSection(const RepetitionSweepView& view);

}  // namespace koopinv::reports::pages
