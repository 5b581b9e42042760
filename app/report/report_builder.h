// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Reports from the run database: the stored runs become reports::Report (series, K, the
/// resolved study read back into its cases), so a report draws what was stored and never
/// recomputes a study.

#include <cstdint>
#include <vector>

#include <QString>

#include "app/store/run_database.h"
#include "reports/base/report_model.h"

namespace koopinv::app {

/// The runs `ids` of `database`, in that order. Unknown ids throw InputError.
reports::Report reportFromDatabase(RunDatabase& database, const std::vector<std::int64_t>& ids);

/// The name of the report's folder: <name>-<first run id>.
QString reportStem(const reports::Report& report);

/// Renders the stored runs `ids` into out/<name>-<first id>/ (or the first free <...>~2, ~3, ...
/// of it; with `force` replacing it: report_folder.h) and returns the path of the main file
/// (report.pdf, or the folder when only PNGs are asked for).
QString renderStoredReport(RunDatabase& database, const std::vector<std::int64_t>& ids, const QString& out,
                           reports::FigureFormats formats, bool force);

}  // namespace koopinv::app
