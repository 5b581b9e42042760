// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file builtin_studies.h
/// The built-in studies: the JSON files of assets/studies/, compiled in as the Qt resources
/// `:/studies/<name>.json`. An alias names several studies at once (`paper`).

#include <optional>

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace koopinv::app {

/// The names of the built-in studies, sorted (aliases not included).
QStringList builtinStudyNames();

/// The names that stand for several built-in studies, sorted.
QStringList builtinStudyAliases();

/// The text of the built-in study `name`, or nothing when there is none.
std::optional<QByteArray> builtinStudyText(const QString& name);

/// The studies an alias stands for, in order (`paper` -> paper-nominal, paper-disturbed,
/// paper-monte-carlo); any other name stands for itself.
QStringList expandStudyName(const QString& name);

}  // namespace koopinv::app
