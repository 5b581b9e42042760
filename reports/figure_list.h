// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_list.h
/// The figures of a report, in order (report.h says which), each with its caption, the runs it
/// draws from and the series it plots (what its sidecar records, sidecar.h).

#include <functional>
#include <vector>

#include <QImage>
#include <QSize>
#include <QString>

#include "reports/base/report_model.h"
#include "reports/base/sidecar.h"

class QCustomPlot;

namespace koopinv::reports {

/// One figure: a plot (draw), or a raster image (image, such as the OSMesa surface), with the
/// runs and data it shows.
struct FigureJob {
  QString stem;
  QString caption;
  std::function<void(QCustomPlot&)> draw;
  std::function<QImage(QSize)> image = {};
  std::vector<const ReportRun*> runs = {};
  std::vector<PlottedSeries> data = {};
};

/// Every figure of `report`, numbered fig1-<kind>, fig2-<kind>, ...
std::vector<FigureJob> figureJobs(const Report& report);

}  // namespace koopinv::reports
