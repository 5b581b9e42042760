// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file case_reader.h
/// Reading the case fields of a study document (internal to app/study): method, plant,
/// relative_degree, reference, operator, simulation, identification, tracking, each checked,
/// with its defaults filled in. The plant is checked against Assumptions 2-3 (plant.h), and the
/// grid relations of the case by gridProblems (study.h), each rejection naming its field.

#include <string>
#include <vector>

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "app/study/json_reader.h"
#include "core/study.h"

namespace koopinv::app::studyfile {

/// The keys of a case: method, plant, relative_degree, reference, operator, simulation,
/// identification, tracking (a study may hold them all, a case of "cases" overrides them).
const QStringList& caseKeys();

/// A reference object ({"kind": "sine", ...}); `relativeDegree` sets a smooth step's smoothness.
Reference readReference(const Node& node, int relativeDegree);

struct CaseReading {
  CaseSpec spec;
  QJsonObject json;  ///< the case's fields, explicit
  std::vector<std::string> warnings;       ///< about the plant, without a path
  std::vector<std::string> fieldWarnings;  ///< "path: reason"
};

/// The case fields of `document` (a study, or a study with a case merged in), labelled `label`.
CaseReading readCase(const QJsonObject& document, const QString& label);

}  // namespace koopinv::app::studyfile
