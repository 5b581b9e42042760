// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_section.h
/// The optional "report" member of a study file (internal to app/study): what a study's report
/// says beyond its numbers. The built-in paper studies use it for the paper's figure captions
/// and claims; a study without it has plain captions and no claims column.
///
///     "report": {
///       "captions": {"tracking": "After the paper's Figure 1",     prefixes of the captions;
///                    "error": "After the paper's Figure 2",        such figures come first
///                    "monte-carlo": "After the paper's Figure 3"},
///       "claim": {"kind": "max-error" | "relative-bound" | "falls-with-repetitions",
///                 "bound": 1e-8,                 max-error: on max |y - y_d|; relative-bound:
///                                                times max |y_d|; not for falls-with-repetitions
///                 "text": "max error at most 1e-8 (exact data)",
///                 "heading": "the paper's claim"},   the column's heading; default "claim"
///       "note": "..."                            a paragraph after the metrics table
///     }
///
/// `captions`, `claim` and `note` are each optional; a claim needs its `kind` and `text`, and a
/// `bound` for max-error and relative-bound. A string must not be empty.

#include <QJsonObject>

#include "app/study/json_reader.h"

namespace koopinv::app::studyfile {

/// The member at `node`, checked, in its explicit form (the claim's heading filled in).
QJsonObject readReportSection(const Node& node);

}  // namespace koopinv::app::studyfile

namespace koopinv::app {

/// A study document without its "report" member: what is computed, not how its report presents
/// it. Two documents that differ only there describe the same experiments and numbers (a plan
/// stays valid, runs diff finds no parameter changed).
QJsonObject withoutPresentation(QJsonObject document);

}  // namespace koopinv::app
