// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// JSON values as the command line writes them: numbers that are not finite as null, a value
/// as compact JSON text, and the leaves of a document by their JSON path (a.b[2].c).

#include <cmath>
#include <iterator>
#include <utility>
#include <vector>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <QStringList>

namespace koopinv {

/// The number, or null when it is not finite (JSON has no NaN or infinity).
inline QJsonValue jsonNumber(double value) { return std::isfinite(value) ? QJsonValue(value) : QJsonValue(); }

/// `value` as compact JSON text: 0.5, "foh", [50.5,100], {"w":0}.
inline QString compactJson(const QJsonValue& value) {
  return QString::fromUtf8(QJsonDocument(QJsonArray{value}).toJson(QJsonDocument::Compact)).mid(1).chopped(1);
}

/// `value` as a message or a comparison shows it: compact JSON text, "(absent)" for an undefined
/// value (a field one side lacks), and, with `longest` > 0, cut to `longest` characters ending
/// in "..." when longer.
inline QString shownJson(const QJsonValue& value, qsizetype longest = 0) {
  if (value.isUndefined()) return QStringLiteral("(absent)");
  QString text = compactJson(value);
  if (longest > 0 && text.size() > longest) text = text.left(longest - 3) + QStringLiteral("...");
  return text;
}

namespace detail {
inline bool isScalar(const QJsonValue& v) { return !v.isArray() && !v.isObject(); }

inline bool allScalars(const QJsonArray& array) {
  for (const QJsonValue v : array)
    if (!isScalar(v)) return false;
  return true;
}

/// An array of scalars on one line, ", " between its elements.
inline QString scalarRow(const QJsonArray& array) {
  QStringList parts;
  for (const QJsonValue v : array) parts << compactJson(v);
  return QLatin1Char('[') + parts.join(QStringLiteral(", ")) + QLatin1Char(']');
}

inline void writeReadable(const QJsonValue& value, int depth, QString& out) {
  const QString inner(2 * (depth + 1), QLatin1Char(' '));
  const QString outer(2 * depth, QLatin1Char(' '));
  if (value.isObject()) {
    const QJsonObject object = value.toObject();
    if (object.isEmpty()) {
      out += QStringLiteral("{}");
      return;
    }
    out += QStringLiteral("{\n");
    for (auto it = object.begin(); it != object.end(); ++it) {
      out += inner + compactJson(it.key()) + QStringLiteral(": ");
      writeReadable(it.value(), depth + 1, out);
      out += std::next(it) == object.end() ? QStringLiteral("\n") : QStringLiteral(",\n");
    }
    out += outer + QLatin1Char('}');
  } else if (value.isArray()) {
    const QJsonArray array = value.toArray();
    if (allScalars(array)) {  // a vector, or a matrix row: one line
      out += scalarRow(array);
      return;
    }
    out += QStringLiteral("[\n");
    for (qsizetype i = 0; i < array.size(); ++i) {
      out += inner;
      if (array[i].isArray() && allScalars(array[i].toArray())) {
        out += scalarRow(array[i].toArray());
      } else {
        writeReadable(array[i], depth + 1, out);
      }
      out += i + 1 == array.size() ? QStringLiteral("\n") : QStringLiteral(",\n");
    }
    out += outer + QLatin1Char(']');
  } else {
    out += compactJson(value);
  }
}

inline void collectLeaves(const QJsonValue& value, const QString& path, bool intoArrays,
                          std::vector<std::pair<QString, QJsonValue>>& leaves) {
  if (value.isObject()) {
    const QJsonObject object = value.toObject();
    for (auto it = object.begin(); it != object.end(); ++it)
      collectLeaves(it.value(), path.isEmpty() ? it.key() : path + QLatin1Char('.') + it.key(), intoArrays, leaves);
    return;
  }
  const QJsonArray array = value.toArray();
  if (intoArrays && value.isArray() && !array.isEmpty() && (array.first().isObject() || array.first().isArray())) {
    for (qsizetype i = 0; i < array.size(); ++i)
      collectLeaves(array[i], QStringLiteral("%1[%2]").arg(path).arg(i), intoArrays, leaves);
    return;
  }
  leaves.emplace_back(path, value);
}
}  // namespace detail

/// A document as a person reads it: indented by two spaces, every array of numbers or strings
/// (a vector, a matrix row) on one line, so a matrix is one row per line. Reads back to the
/// same value.
inline QString readableJson(const QJsonValue& value) {
  QString out;
  detail::writeReadable(value, 0, out);
  return out + QLatin1Char('\n');
}

/// The leaves of `value` by JSON path, in document order. Objects are always entered; arrays of
/// objects or arrays (the cases, a matrix) only when `intoArrays`, otherwise they are leaves.
inline std::vector<std::pair<QString, QJsonValue>> jsonLeaves(const QJsonValue& value, bool intoArrays) {
  std::vector<std::pair<QString, QJsonValue>> leaves;
  detail::collectLeaves(value, QString(), intoArrays, leaves);
  return leaves;
}

}  // namespace koopinv
