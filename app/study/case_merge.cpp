// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/case_merge.h"

#include <QRegularExpression>

namespace koopinv::app::studyfile {

/// Whether `override` selects another variant of an object than `base` does: another
/// reference `kind`, or the other plant form (A, B, C against numerator, denominator).
bool switchesVariant(const QJsonObject& base, const QJsonObject& override) {
  const QString kind = QStringLiteral("kind");
  if (override.contains(kind) && override.value(kind) != base.value(kind)) return true;
  const auto form = [](const QJsonObject& o) {
    if (o.contains(QStringLiteral("A"))) return 1;
    if (o.contains(QStringLiteral("numerator")) || o.contains(QStringLiteral("denominator"))) return 2;
    return 0;
  };
  return form(override) != 0 && form(base) != 0 && form(override) != form(base);
}

/// `base` with `override` merged in: objects merge key by key, arrays and scalars replace, and
/// an object that switches variant (switchesVariant) replaces the study's whole object.
QJsonObject merged(QJsonObject base, const QJsonObject& override) {
  for (auto it = override.constBegin(); it != override.constEnd(); ++it) {
    const QJsonValue current = base.value(it.key());
    if (current.isObject() && it.value().isObject() &&
        !switchesVariant(current.toObject(), it.value().toObject()))
      base.insert(it.key(), merged(current.toObject(), it.value().toObject()));
    else
      base.insert(it.key(), it.value());
  }
  return base;
}

/// The fields of `a` that differ from `b`, recursively into objects.
QJsonObject difference(const QJsonObject& a, const QJsonObject& b) {
  QJsonObject result;
  for (auto it = a.constBegin(); it != a.constEnd(); ++it) {
    const QJsonValue other = b.value(it.key());
    if (it.value().isObject() && other.isObject()) {
      const QJsonObject inner = difference(it.value().toObject(), other.toObject());
      if (!inner.isEmpty()) result.insert(it.key(), inner);
    } else if (it.value() != other) {
      result.insert(it.key(), it.value());
    }
  }
  return result;
}

/// Whether the value at `path` of a merged case came from the case's `override`: the override
/// holds the path, or replaced a value that contains it. Only the path up to the first space
/// counts ("identification.samples (last sample time)").
bool fromOverride(const QJsonObject& override, const QString& path) {
  static const QRegularExpression step(QStringLiteral(R"([^.\[\]]+|\[\d+\])"));
  QJsonValue current = override;
  bool entered = false;
  for (auto it = step.globalMatch(path.section(' ', 0, 0)); it.hasNext();) {
    const QString token = it.next().captured();
    if (!current.isObject()) return true;
    if (token.startsWith('[')) return false;
    current = current.toObject().value(token);
    if (current.isUndefined()) return false;
    entered = true;
  }
  return entered;
}

}  // namespace koopinv::app::studyfile
