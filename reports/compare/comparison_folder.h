// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file comparison_folder.h
/// The output folder of `koopinv compare` (--out DIR, default koopinv-compare/): a diff image
/// for every page whose pixels differ at all, then index.html, the summary page
/// (summary_page.h), written last so that it exists only when everything it shows does.

#include <QString>

#include "reports/compare/directory_comparison.h"

namespace koopinv::reports {

/// The diff image of page `page` (1-based) of a figure: <out>/<path>-diff.png, or
/// <out>/<path>-p<k>-diff.png for page k when either side has several pages.
QString diffImagePath(const QString& out, const QString& path, const FigureComparison& comparison, int page);

/// Writes the diff images and then the summary page into `out`, creating the folders it needs;
/// returns the path of index.html. Throws InputError when a folder cannot be created ("--out:
/// cannot create the folder <out>"), FileError when a file cannot be written.
QString writeComparisonFolder(const ComparisonSummary& summary, const QString& out);

}  // namespace koopinv::reports
