// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/sidecar_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include <QJsonArray>
#include <QStringList>

#include "common/files.h"
#include "common/json_text.h"
#include "reports/base/sidecar.h"

namespace koopinv::reports {
namespace {

/// |a - b| with NaN against NaN equal and NaN against a number infinitely far.
double distance(double a, double b) {
  if (a == b) return 0.0;
  const bool na = std::isnan(a), nb = std::isnan(b);
  if (na && nb) return 0.0;
  if (na || nb) return std::numeric_limits<double>::infinity();
  return std::abs(a - b);
}

/// The time series plotted with `name` ("<label>: t" beside "<label>: y"), if any.
const SidecarSeries* timeOf(const std::vector<SidecarSeries>& series, const QString& name) {
  const qsizetype colon = name.lastIndexOf(QStringLiteral(": "));
  const QString t = colon < 0 ? QStringLiteral("t") : name.left(colon) + QStringLiteral(": t");
  if (t == name) return nullptr;
  for (const SidecarSeries& s : series)
    if (s.name == t) return &s;
  return nullptr;
}

/// A field's value as a note shows it (SidecarNote).
QString noteText(const QJsonValue& value) { return shownJson(value, 100); }

/// The fields other than the series that differ, those that explain a change of pixels first:
/// who drew the figure, with what, from which runs.
std::vector<SidecarNote> notesOf(const QJsonObject& reference, const QJsonObject& candidate) {
  QStringList fields = reference.keys();
  for (const QString& key : candidate.keys())
    if (!reference.contains(key)) fields << key;
  fields.sort();
  const QStringList first{QStringLiteral("runs"), QStringLiteral("renderer"), QStringLiteral("font"),
                          QStringLiteral("qt_version"), QStringLiteral("qcustomplot_version"),
                          QStringLiteral("rasteriser"), QStringLiteral("png_size")};
  std::stable_sort(fields.begin(), fields.end(), [&](const QString& x, const QString& y) {
    const auto rank = [&](const QString& f) { const qsizetype i = first.indexOf(f); return i < 0 ? first.size() : i; };
    return rank(x) < rank(y);
  });
  std::vector<SidecarNote> notes;
  for (const QString& field : fields) {
    if (field == QStringLiteral("series")) continue;
    const QJsonValue x = reference.value(field), y = candidate.value(field);
    if (x == y) continue;
    notes.push_back({field, noteText(x), noteText(y)});
  }
  return notes;
}

}  // namespace

QString dataVerdictName(DataVerdict verdict) {
  switch (verdict) {
    case DataVerdict::identical: return QStringLiteral("identical");
    case DataVerdict::withinTolerance: return QStringLiteral("within tolerance");
    case DataVerdict::differs: return QStringLiteral("differs");
  }
  return QString();
}

CheckedSidecar::CheckedSidecar(QJsonObject document, QString where) : document_(std::move(document)), where_(std::move(where)) {}

const std::vector<SidecarSeries>& CheckedSidecar::series() const {
  std::call_once(decoded_, [this] { series_ = sidecarSeries(document_, where_); });
  return series_;
}

DataComparison compareSidecars(const QJsonObject& reference, const QJsonObject& candidate, double dataTolerance) {
  return compareSidecars(CheckedSidecar(reference, QStringLiteral("reference sidecar")), CheckedSidecar(candidate, QStringLiteral("new sidecar")),
                         dataTolerance);
}

DataComparison compareSidecars(const CheckedSidecar& referenceSidecar, const CheckedSidecar& candidateSidecar, double dataTolerance) {
  DataComparison result;
  result.dataTolerance = dataTolerance;
  if (&referenceSidecar == &candidateSidecar) {
    // Every series found and equal to itself (a second one of a name is told apart by its
    // order), every other field too.
    result.seriesCompared = referenceSidecar.document().value(QStringLiteral("series")).toArray().size();
    return result;
  }
  const QJsonObject& reference = referenceSidecar.document();
  const QJsonObject& candidate = candidateSidecar.document();
  const std::vector<SidecarSeries>& a = referenceSidecar.series();
  const std::vector<SidecarSeries>& b = candidateSidecar.series();
  std::map<QString, const SidecarSeries*> byName;
  for (const SidecarSeries& s : b) byName[s.name] = &s;
  bool identical = true, comparable = true;
  std::set<QString> inReference;
  for (const SidecarSeries& s : a) {
    inReference.insert(s.name);
    const auto found = byName.find(s.name);
    SeriesDifference d;
    d.name = s.name;
    d.referenceCount = static_cast<qint64>(s.values.size());
    if (found == byName.end()) {
      d.change = SeriesDifference::Change::removed;
      result.differences.push_back(d);
      identical = comparable = false;
      continue;
    }
    const SidecarSeries& t = *found->second;
    ++result.seriesCompared;
    d.newCount = static_cast<qint64>(t.values.size());
    if (s.values.size() != t.values.size()) {
      d.change = SeriesDifference::Change::count;
      result.differences.push_back(d);
      identical = comparable = false;
      continue;
    }
    if (s.bytes == t.bytes) continue;
    identical = false;
    for (Eigen::Index i = 0; i < s.values.size(); ++i) {
      const double gap = distance(s.values(i), t.values(i));
      if (gap == 0.0) continue;
      ++d.differingValues;
      if (d.index < 0 || gap > d.maxAbsDifference) {
        d.maxAbsDifference = gap;
        d.index = static_cast<qint64>(i);
        d.referenceValue = s.values(i);
        d.newValue = t.values(i);
      }
    }
    result.maxAbsDifference = std::max(result.maxAbsDifference, d.maxAbsDifference);
    if (d.maxAbsDifference > dataTolerance) {
      if (const SidecarSeries* time = timeOf(b, s.name); time && time->values.size() == t.values.size())
        d.t = time->values(static_cast<Eigen::Index>(d.index));
      result.differences.push_back(d);
    }
  }
  for (const SidecarSeries& s : b) {
    if (inReference.count(s.name)) continue;
    SeriesDifference d;
    d.name = s.name;
    d.change = SeriesDifference::Change::added;
    d.newCount = static_cast<qint64>(s.values.size());
    result.differences.push_back(d);
    identical = comparable = false;
  }
  if (identical) {
    result.verdict = DataVerdict::identical;
  } else if (comparable && result.differences.empty()) {
    result.verdict = DataVerdict::withinTolerance;
  } else {
    result.verdict = DataVerdict::differs;
  }
  result.notes = notesOf(reference, candidate);
  return result;
}

std::shared_ptr<const CheckedSidecar> SidecarCache::read(const QString& path) {
  std::shared_ptr<Slot> slot;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<Slot>& found = byPath_[path];
    if (!found) found = std::make_shared<Slot>();
    slot = found;
  }
  std::call_once(slot->once, [&] {
    try {
      // readSidecar reads the file first: the same failure, if it cannot be read.
      const QByteArray bytes = readNamedFile(path);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (const auto same = byContent_.find(bytes); same != byContent_.end()) {
          slot->sidecar = same->second;
          return;
        }
      }
      auto sidecar = std::make_shared<const CheckedSidecar>(readSidecar(path), path);
      const std::lock_guard<std::mutex> lock(mutex_);
      slot->sidecar = byContent_.emplace(bytes, std::move(sidecar)).first->second;
    } catch (...) {
      slot->error = std::current_exception();
    }
  });
  if (slot->error) std::rethrow_exception(slot->error);
  return slot->sidecar;
}

}  // namespace koopinv::reports
