// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file comparison_text.h
/// What `koopinv compare` prints of a comparison of REF and NEW: text, one verdict per figure
/// (with its lines from describeComparison when it is not identical), or one JSON document.

#include <QJsonObject>
#include <QString>

#include "reports/compare/directory_comparison.h"

namespace koopinv::reports {

/// "comparing NEW (new) with REF (reference): RMS tolerance T, data tolerance D", a line.
QString headerText(const ComparisonSummary& summary);

/// The counts in one line: "2 of 21 figure(s) differ, 1 file(s) missing in NEW, ...".
QString countsLine(const ComparisonSummary& summary);

/// The JSON document's fields about REF and NEW as a whole: reference, new, tolerance,
/// data_tolerance, differs, missing, extra, ignored.
QJsonObject summaryJson(const ComparisonSummary& summary);

/// One figure in the JSON document; its pages name their diff images in `diffFolder` (empty:
/// none was written, as with --update).
QJsonObject entryJson(const SummaryEntry& entry, const QString& diffFolder);

/// The text of a comparison written into `out`, whose summary page is `index`: the header, a
/// verdict per figure, the sidecars missing and extra, the files ignored, the counts, the page.
QString comparisonText(const ComparisonSummary& summary, const QString& out, const QString& index);

/// The JSON document of a comparison written into `out`: summaryJson, "figures", "summary".
QJsonObject comparisonJson(const ComparisonSummary& summary, const QString& out, const QString& index);

}  // namespace koopinv::reports
