// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file summary_page.h
/// The summary page of a comparison of REF and NEW: one self-contained HTML document (CSS
/// inline, images as base64 data URIs, no script, no external URL).

#include <QByteArray>

#include "reports/compare/directory_comparison.h"

namespace koopinv::reports {

/// The summary page: the verdict over all, a table of every figure, then every pair to review
/// with reference, new and diff side by side, its numbers and data verdict, differing pairs
/// first; the identical ones as a gallery of thumbnails; the files missing, extra and ignored.
QByteArray summaryHtml(const ComparisonSummary& summary);

}  // namespace koopinv::reports
