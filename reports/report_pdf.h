// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_pdf.h
/// report.pdf: the text pages (pages/pages.h) laid out on A4 by QTextDocument, then the figures
/// as vectors, two to a page with their captions, then the reproducibility block; every page
/// numbered in its footer. Text stays selectable.

#include <vector>

#include <QByteArray>

#include "reports/figure_list.h"
#include "reports/base/report_model.h"

namespace koopinv::reports {

/// The bytes of report.pdf (its creation date is pinned by the caller, figure_export.h).
QByteArray reportPdf(const Report& report, const std::vector<FigureJob>& jobs);

}  // namespace koopinv::reports
