// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The machine (JSON) and human (text) forms of runs. Field names are the product's
/// vocabulary: the same words as the study file, the docs and the database.
///
///     {"runs": [{"study", "seed", "status", "cases": [{"label", "method", "status", "K",
///       "rank", "threshold", "singular_values", "residual", "experiments", "diverged_at",
///       "metrics": {"max_abs_error", "rms_error", "clean_max_abs_error", "clean_rms_error",
///       "sample_max_abs_error", "max_abs_u", "max_abs_du_dt"}, "warnings": [{"code", "message"}]}]}]}
///
/// Values that do not apply are null (metrics of a diverged case, a sample metric without
/// sample times in the window).

#include <QJsonObject>
#include <QString>

#include "app/run/run_executor.h"
#include "core/plant.h"

namespace koopinv::app {

QJsonObject caseJson(const CaseResult& result);
QJsonObject runJson(const RunResult& run);

/// The warnings of a run's entries (core/diagnostics.h), one line each for stderr:
/// "koopinv: warning: <study> seed <s>, <entry>: <message> [<code>]".
QString warningsText(const RunResult& run);
int warningCount(const RunResult& run);

/// The readable summary of a run: plant properties, rank and singular values, metrics.
QString runSummary(const RunResult& run);

/// "order 4, relative degree 2, poles ..., zeros ... (right half plane: ...), ..."
QString plantSummary(const PlantProperties& properties);

}  // namespace koopinv::app
