// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file pages.h
/// The text pages of report.pdf, as HTML sections drawn from the stored runs only (report.h
/// lists the contents; report_pdf.h lays them out).
///
/// | section | shows |
/// |---|---|
/// | titleSection           | the runs (ids, studies, seeds, dates, code versions), where measured runs came from, the studies' descriptions |
/// | plantSection           | the plant of a run: A, B, C, G, x0, poles, zeros (right half plane marked), relative degree, gains |
/// | settingsSection        | the resolved study by JSON path |
/// | resultsSection         | the identification and tracking metrics of every listed entry against the study's claim, notes, the spread over seeds |
/// | reproducibilitySection | the commands that replay each run, the libraries, the host, the times |
/// | methodsSection         | a run with test references | per case: method, design, experiments, lambda, rank; per test reference max abs(C x - y_d) beside the stable inverse's (the floor) |
/// | designsSection         | a run with shifted-design cases | each against the per-basis case with the same training: experiments, relative difference of the stored K, ratio of the errors, the verdict under noise |
/// | repetitionSweepSection | a sweep over M (repetitionSweepOf) | per noise level the median error at the smallest and largest M, their ratio and the fitted slope, against 1/sqrt(M) |
/// | repetitionTablesSection | a sweep over M over several runs, in place of the tables of every entry | per noise level a table: per M the median over the runs of the identification's numbers and of the tracking errors |
///
/// A run's results and specs are per entry (case, test reference), the entries of a case next
/// to each other (report.h).

#include <QString>

#include "reports/base/figure_views.h"
#include "reports/base/report_model.h"

namespace koopinv::reports::pages {

QString titleSection(const Report& report);
QString plantSection(const ReportRun& run);
QString settingsSection(const ReportRun& run);
QString resultsSection(const Report& report);
QString reproducibilitySection(const Report& report);

QString methodsSection(const ReportRun& run);
/// Empty when the run has no shifted-design case.
QString designsSection(const ReportRun& run);
QString repetitionSweepSection(const RepetitionSweepView& view);
QString repetitionTablesSection(const RepetitionSweepView& view);

}  // namespace koopinv::reports::pages
