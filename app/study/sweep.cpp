// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/sweep.h"

#include <optional>

#include "app/study/case_reader.h"
#include "common/suggestion.h"

namespace koopinv::app::studyfile {

namespace {

/// Sweeps larger than this are refused: they are almost certainly a mistake.
constexpr qsizetype kMostSweepPoints = 100000;
/// Cases that keep their series when a sweep study does not say (store_series).
constexpr qsizetype kDefaultStoredSweepPoints = 5;

/// `object` with the value at the dotted `path` set.
QJsonObject withPath(QJsonObject object, const QStringList& path, const QJsonValue& value) {
  if (path.size() == 1) {
    object.insert(path.front(), value);
    return object;
  }
  object.insert(path.front(), withPath(object.value(path.front()).toObject(), path.mid(1), value));
  return object;
}

}  // namespace

/// The axes of "sweep": {"operator.N": [2, 4], "operator.dt": [0.25, 0.5]}.
std::vector<SweepAxis> sweepAxes(const Node& node) {
  std::vector<SweepAxis> axes;
  if (node.missing()) return axes;
  if (!node.value.isObject() || node.value.toObject().isEmpty())
    reject(node, QStringLiteral("an object of case fields and their values, e.g. {\"operator.N\": [10, 20]}"));
  qsizetype points = 1;
  const QJsonObject sweep = node.value.toObject();
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const Node axis{it.value(), QStringLiteral("sweep[\"%1\"]").arg(it.key())};
    const QString head = it.key().section(QLatin1Char('.'), 0, 0);
    if (!caseKeys().contains(head) || it.key().split(QLatin1Char('.')).contains(QString())) {
      const std::optional<QString> closest = closestName(head, caseKeys());
      throw InputError(axis.path, QStringLiteral("expected a case field such as operator.N (one of %1, then its keys), got \"%2\"%3")
                                      .arg(caseKeys().join(QStringLiteral(", ")), it.key(),
                                           closest ? "; did you mean \"" + *closest + it.key().mid(head.size()) + "\"?" : QString()));
    }
    if (!it.value().isArray() || it.value().toArray().isEmpty())
      reject(axis, QStringLiteral("a non-empty array of values"));
    for (const QJsonValue& v : it.value().toArray())
      if (!v.isDouble() && !v.isString() && !v.isBool()) reject(axis, QStringLiteral("an array of numbers or strings"));
    points *= it.value().toArray().size();
    if (points > kMostSweepPoints)
      throw InputError(node.path, QStringLiteral("expected at most %1 points, got more").arg(kMostSweepPoints));
    axes.push_back({it.key(), it.value().toArray()});
  }
  return axes;
}

std::vector<SweepPoint> sweepPoints(const std::vector<SweepAxis>& axes) {
  std::vector<SweepPoint> points{SweepPoint{}};
  for (const SweepAxis& axis : axes) {
    std::vector<SweepPoint> next;
    for (const SweepPoint& point : points) {
      for (const QJsonValue& value : axis.values) {
        const QString name = axis.path.section(QLatin1Char('.'), -1);
        const QString text = value.isString() ? value.toString() : compact(value);
        next.push_back({withPath(point.override, axis.path.split(QLatin1Char('.')), value),
                        point.label.isEmpty() ? name + '=' + text : point.label + ' ' + name + '=' + text});
      }
    }
    points = std::move(next);
  }
  return points;
}

/// Which cases keep their series: "all", "none", a list of labels, or by default all cases, or
/// for a sweep a handful spread over it (the first and last among them).
std::vector<bool> storedSeries(const Node& node, const QStringList& labels, bool swept) {
  const auto all = [&](bool keep) { return std::vector<bool>(static_cast<std::size_t>(labels.size()), keep); };
  if (node.missing()) {
    if (!swept || labels.size() <= kDefaultStoredSweepPoints) return all(true);
    std::vector<bool> keep = all(false);
    for (qsizetype i = 0; i < kDefaultStoredSweepPoints; ++i)
      keep[static_cast<std::size_t>(i * (labels.size() - 1) / (kDefaultStoredSweepPoints - 1))] = true;
    return keep;
  }
  if (node.value == QJsonValue(QStringLiteral("all"))) return all(true);
  if (node.value == QJsonValue(QStringLiteral("none"))) return all(false);
  if (!node.value.isArray()) reject(node, QStringLiteral("\"all\", \"none\" or an array of case labels"));
  std::vector<bool> keep = all(false);
  for (qsizetype i = 0; i < node.value.toArray().size(); ++i) {
    const Node entry = node.element(i);
    const qsizetype at = labels.indexOf(entry.value.toString());
    if (!entry.value.isString() || at < 0)
      reject(entry, QStringLiteral("the label of a case (such as \"%1\")").arg(labels.front()));
    keep[static_cast<std::size_t>(at)] = true;
  }
  return keep;
}

}  // namespace koopinv::app::studyfile
