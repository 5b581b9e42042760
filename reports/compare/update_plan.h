// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file update_plan.h
/// `koopinv compare --update REF NEW`: each new figure that differs or is missing in REF is
/// copied, with its sidecar, over the reference. Nothing is deleted: references missing in NEW
/// are listed and kept. The plan is made (and printed) before anything is copied.

#include <vector>

#include <QJsonArray>
#include <QJsonObject>
#include <QString>

#include "reports/compare/directory_comparison.h"

namespace koopinv::reports {

/// A copy of one new file over its reference.
struct Replacement {
  QString from, to;
};

struct UpdatePlan {
  /// As printed before anything is copied: the header, the counts, then a line for each figure
  /// replaced ("and its sidecar" when that changes too), added or kept, or "nothing to replace".
  QString text;
  std::vector<Replacement> copies;  ///< figures and sidecars; a sidecar shared by a PNG and a PDF once
  QJsonArray replaced, kept;        ///< for the JSON document
  QString done;                     ///< printed after the copies, when there are any
};

/// The plan of --update for REF and NEW compared (without images). Reads the sidecars that
/// exist on both sides, to copy only those that differ; throws InputError when one cannot be
/// read.
UpdatePlan planUpdate(const ComparisonSummary& summary);

/// Makes the copies of the plan, each file written whole or not at all. Throws InputError when
/// a folder cannot be created or a file read, FileError when one cannot be written.
void applyUpdate(const UpdatePlan& plan);

/// The JSON document of --update: summaryJson, "figures", "replaced", "kept".
QJsonObject updateJson(const ComparisonSummary& summary, const UpdatePlan& plan);

}  // namespace koopinv::reports
