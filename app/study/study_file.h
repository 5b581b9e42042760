// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file study_file.h
/// Reading a study file (docs/study-files.md) into core's Study, with every field checked.
///
///     parseStudy(json):
///         document = the top-level object
///         base     = parse the study without its cases (defaults filled in, plant checked
///                    against Assumptions 2-3, grid relations checked by gridProblems)
///         for each case i:  merged = base document <- case i's overrides (objects merge key
///                           by key, arrays and scalars replace); parse merged as the base
///
/// A "sweep" ({"operator.N": [2, 4], "operator.dt": [0.25, 0.5]}) turns every case into one
/// case per combination of the values, labelled by them ("N=2 dt=0.25"; "<case> N=2 dt=0.25"
/// when the study names its cases); the values override the case as a case overrides the study.
///
/// Every rejection is an InputError whose message starts with the JSON path of the field
/// (`identification.samples.count: expected a positive integer, got -3`); an error that comes
/// from a case's override has the path prefixed by `cases[i].`.

#include <stdexcept>
#include <string>
#include <vector>

#include <QByteArray>
#include <QJsonObject>
#include <QString>

#include "app/study/loaded_study.h"
#include "common/errors.h"
#include "core/study.h"

namespace koopinv::app {


/// Parses and validates a study document. `source` names it in messages and in the result.
/// Throws InputError.
LoadedStudy parseStudy(const QByteArray& json, const QString& source);

/// A reference object as in a study file ({"kind": "sine", ...}); errors are InputErrors whose
/// path starts with `path`. `relativeDegree` sets a smooth step's smoothness.
Reference parseReference(const QJsonValue& value, int relativeDegree, const QString& path);

/// A built-in study by name, else the study file at that path. Throws InputError.
LoadedStudy loadStudy(const QString& nameOrPath);

}  // namespace koopinv::app
