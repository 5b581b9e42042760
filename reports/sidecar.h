// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file sidecar.h
/// A figure's sidecar, <figure>.json beside <figure>.png and <figure>.pdf: what the figure
/// shows, so that a comparison of figures can tell a change of the numbers from a change of the
/// rasterisation (compare/figure_compare.h).
///
///     {"figure": "fig1-tracking", "kind": "tracking", "caption", "report",
///      "runs": [{"run_id", "study", "seed"}],
///      "series": [{"name", "count", "sha256", "min", "max", "mean", "float64_le_base64"}],
///      "png_size": [w, h], "renderer", "font", "qt_version", "qcustomplot_version", "rasteriser"}
///
/// Each series holds every plotted value, lossless: `count` little-endian IEEE 754 doubles
/// (common/float64_bytes.h), base64-encoded, with their SHA-256; min, max and mean are over the
/// finite values (null when there are none).

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <QJsonObject>
#include <QString>

namespace koopinv::reports {

/// A series a figure plots, by name.
struct PlottedSeries {
  QString name;
  Eigen::RowVectorXd values;
};

/// A run a figure draws from.
struct SidecarRun {
  std::int64_t runId = 0;
  QString study;
  std::uint64_t seed = 0;
};

/// What a sidecar records of one figure.
struct Sidecar {
  QString figure;    ///< the file stem, fig<N>-<kind>
  QString caption;
  QString report;    ///< the report's name
  std::vector<SidecarRun> runs;
  std::vector<PlottedSeries> series;
  QString renderer;  ///< the software that drew it, "koopinv <version> (<git describe>)"
  bool raster = false;  ///< an OSMesa image rather than a QCustomPlot drawing
};

/// The sidecar's JSON document, with the style's PNG size and font and the versions of Qt and
/// QCustomPlot in use.
QJsonObject sidecarJson(const Sidecar& sidecar);

}  // namespace koopinv::reports
