// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file json_reader.h
/// Reading the values of a study file at their JSON path (internal to app/study). Every reader
/// checks the value and rejects it with an InputError whose path is the value's own
/// (`identification.samples.count: expected a positive integer, got -3`), or, for a missing
/// required field, "required field is missing (expected ...)".

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <QJsonArray>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <QStringList>

#include "common/errors.h"

namespace koopinv::app::studyfile {

/// A JSON value and the path it was read from; `value` is undefined for a missing field.
struct Node {
  QJsonValue value;
  QString path;

  bool missing() const { return value.isUndefined(); }
  Node field(const QString& key) const {
    return {value.toObject().value(key), path.isEmpty() ? key : path + '.' + key};
  }
  Node element(qsizetype i) const {
    return {value.toArray().at(i), path + '[' + QString::number(i) + ']'};
  }
};

/// The value as compact JSON, shortened when long (the "got ..." of a message).
QString compact(const QJsonValue& value);

/// Rejects the value at `node`: "expected <expected>, got <value>", or "required field is
/// missing (expected <expected>)".
[[noreturn]] void reject(const Node& node, const QString& expected);

/// The object at `node`, whose keys must be among `keys`; an unknown key is refused naming the
/// closest allowed one when it is close (common/suggestion.h): `tracking.horizn: unknown key;
/// did you mean "horizon"? (expected one of ...)`.
QJsonObject object(const Node& node, const QStringList& keys);

/// The range a number must lie in.
enum class Range { any, positive, nonNegative, unitInterval };

/// A finite number in `range`; with a fallback, the fallback when the field is missing.
double number(const Node& node, Range range = Range::any);
double number(const Node& node, Range range, double fallback);

/// The value when it is a whole number representable as qint64.
std::optional<qint64> integral(const QJsonValue& value);

/// A positive integer that fits an int; with a fallback, the fallback when the field is missing.
int positiveInteger(const Node& node);
int positiveInteger(const Node& node, int fallback);

QString nonEmptyString(const Node& node);

/// The index of the string at `node` in `names`.
qsizetype choice(const Node& node, const QStringList& names);

/// "an array of <size> numbers".
QString arrayOf(Eigen::Index size);

/// An array of `size` numbers (`expected` says what in the message).
Eigen::VectorXd vector(const Node& node, Eigen::Index size, const QString& expected);
Eigen::VectorXd vector(const Node& node, Eigen::Index size);

/// An optional array: zeros when missing.
Eigen::VectorXd vectorOrZeros(const Node& node, Eigen::Index size, const QString& expected);

/// A non-empty square array of arrays of numbers.
Eigen::MatrixXd squareMatrix(const Node& node);

/// Polynomial coefficients, highest power first, with a non-zero leading coefficient.
std::vector<double> coefficients(const Node& node);

}  // namespace koopinv::app::studyfile
