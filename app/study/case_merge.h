// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file case_merge.h
/// How a case of "cases" (or a point of "sweep") overrides the study it belongs to (internal to
/// app/study): objects merge key by key, arrays and scalars replace, and an object that switches
/// variant (another reference kind, the other plant form) replaces the study's whole object.

#include <QJsonObject>
#include <QString>

namespace koopinv::app::studyfile {

/// Whether `override` selects another variant of an object than `base` does: another
/// reference `kind`, or the other plant form (A, B, C against numerator, denominator).
bool switchesVariant(const QJsonObject& base, const QJsonObject& override);

/// `base` with `override` merged in (see above).
QJsonObject merged(QJsonObject base, const QJsonObject& override);

/// The fields of `a` that differ from `b`, recursively into objects.
QJsonObject difference(const QJsonObject& a, const QJsonObject& b);

/// Whether the value at `path` of a merged case came from the case's `override`: the override
/// holds the path, or replaced a value that contains it. Only the path up to the first space
/// counts ("identification.samples (last sample time)").
bool fromOverride(const QJsonObject& override, const QString& path);

}  // namespace koopinv::app::studyfile
