// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_pdf.h
/// report.pdf: the text pages (pages/pages.h) laid out on A4 by QTextDocument, then the figures
/// as vectors, two to a page with their captions, then the reproducibility block; every page
/// numbered in its footer. Text stays selectable.

#include <cstddef>
#include <functional>
#include <vector>

#include <QByteArray>
#include <QRectF>

#include "reports/figure_list.h"
#include "reports/base/report_model.h"

class QCPPainter;

namespace koopinv::reports {

/// Draws figure `index` of the jobs into `box` (page coordinates, 96 dpi) of the report's page.
/// The caller draws each figure once for all of its files (report.cpp), so the figure comes to
/// the page from the plot its PNG and PDF were drawn from.
using FigurePainter = std::function<void(std::size_t index, QCPPainter& page, const QRectF& box)>;

/// The bytes of report.pdf (its creation date is pinned by the caller, figure_export.h). Calls
/// `paint` once for each job, in order, between the text pages and the reproducibility block.
QByteArray reportPdf(const Report& report, const std::vector<FigureJob>& jobs, const FigurePainter& paint);

}  // namespace koopinv::reports
