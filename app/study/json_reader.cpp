// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/json_reader.h"

#include <cmath>
#include <limits>

#include "common/json_text.h"
#include "common/suggestion.h"

namespace koopinv::app::studyfile {

namespace {

QString expectedNumber(Range range) {
  switch (range) {
    case Range::any: return QStringLiteral("a number");
    case Range::positive: return QStringLiteral("a positive number");
    case Range::nonNegative: return QStringLiteral("a non-negative number");
    case Range::unitInterval: return QStringLiteral("a number in (0, 1)");
  }
  return {};
}

bool inRange(double x, Range range) {
  switch (range) {
    case Range::any: return true;
    case Range::positive: return x > 0.0;
    case Range::nonNegative: return x >= 0.0;
    case Range::unitInterval: return x > 0.0 && x < 1.0;
  }
  return false;
}

}  // namespace

QString compact(const QJsonValue& value) { return shownJson(value, 60); }

[[noreturn]] void reject(const Node& node, const QString& expected) {
  if (node.missing())
    throw InputError(node.path, "required field is missing (expected " + expected + ")");
  throw InputError(node.path, "expected " + expected + ", got " + compact(node.value));
}

QJsonObject object(const Node& node, const QStringList& keys) {
  if (!node.value.isObject()) reject(node, QStringLiteral("an object"));
  const QJsonObject json = node.value.toObject();
  for (const QString& key : json.keys()) {
    if (keys.contains(key)) continue;
    const std::optional<QString> closest = closestName(key, keys);
    throw InputError(node.field(key).path, QStringLiteral("unknown key%1 (expected one of %2)")
                                               .arg(closest ? "; did you mean \"" + *closest + "\"?" : QString(),
                                                    keys.join(QStringLiteral(", "))));
  }
  return json;
}

double number(const Node& node, Range range) {
  const double x = node.value.toDouble();
  if (!node.value.isDouble() || !std::isfinite(x) || !inRange(x, range))
    reject(node, expectedNumber(range));
  return x;
}

double number(const Node& node, Range range, double fallback) {
  return node.missing() ? fallback : number(node, range);
}

std::optional<qint64> integral(const QJsonValue& value) {
  if (!value.isDouble()) return std::nullopt;
  const double x = value.toDouble();
  if (!(std::abs(x) < 0x1p63) || std::trunc(x) != x) return std::nullopt;
  return value.toInteger(static_cast<qint64>(x));
}

int positiveInteger(const Node& node) {
  const std::optional<qint64> n = integral(node.value);
  if (!n || *n < 1 || *n > std::numeric_limits<int>::max())
    reject(node, QStringLiteral("a positive integer"));
  return static_cast<int>(*n);
}

int positiveInteger(const Node& node, int fallback) {
  return node.missing() ? fallback : positiveInteger(node);
}

QString nonEmptyString(const Node& node) {
  if (!node.value.isString() || node.value.toString().isEmpty())
    reject(node, QStringLiteral("a non-empty string"));
  return node.value.toString();
}

qsizetype choice(const Node& node, const QStringList& names) {
  const qsizetype i = names.indexOf(node.value.toString());
  if (!node.value.isString() || i < 0) reject(node, "one of " + names.join(QStringLiteral(", ")));
  return i;
}

QString arrayOf(Eigen::Index size) { return QStringLiteral("an array of %1 numbers").arg(size); }

Eigen::VectorXd vector(const Node& node, Eigen::Index size, const QString& expected) {
  if (!node.value.isArray() || node.value.toArray().size() != size) reject(node, expected);
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) v(i) = number(node.element(i));
  return v;
}

Eigen::VectorXd vector(const Node& node, Eigen::Index size) {
  return vector(node, size, arrayOf(size));
}

Eigen::VectorXd vectorOrZeros(const Node& node, Eigen::Index size, const QString& expected) {
  if (node.missing()) return Eigen::VectorXd::Zero(size);
  return vector(node, size, expected);
}

Eigen::MatrixXd squareMatrix(const Node& node) {
  if (!node.value.isArray() || node.value.toArray().isEmpty())
    reject(node, QStringLiteral("a non-empty square array of arrays of numbers"));
  const Eigen::Index n = node.value.toArray().size();
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index i = 0; i < n; ++i) A.row(i) = vector(node.element(i), n).transpose();
  return A;
}

std::vector<double> coefficients(const Node& node) {
  if (!node.value.isArray() || node.value.toArray().isEmpty())
    reject(node, QStringLiteral("a non-empty array of numbers"));
  std::vector<double> c;
  for (qsizetype i = 0; i < node.value.toArray().size(); ++i) c.push_back(number(node.element(i)));
  if (c.front() == 0.0) reject(node.element(0), QStringLiteral("a non-zero leading coefficient"));
  return c;
}

}  // namespace koopinv::app::studyfile
