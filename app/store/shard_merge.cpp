// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/store/shard_merge.h"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>

#include <QFileInfo>
#include <QJsonDocument>

#include "app/store/run_database.h"
#include "common/errors.h"
#include "common/json_text.h"

namespace koopinv::app {
namespace {

/// A part and the input that holds it.
struct PartRef {
  std::size_t input = 0;
  PartListing listing;
};

/// The parts of one run (study, seed), in the order they were found, then by shard.
struct Group {
  QString study;
  std::uint64_t seed = 0;
  std::vector<PartRef> parts;
};

QString runName(const Group& group) { return QStringLiteral("%1 seed %2").arg(group.study).arg(group.seed); }

QString shardName(const PartListing& part) { return QStringLiteral("shard %1/%2").arg(part.shardIndex).arg(part.shardCount); }

/// Increasing positions as "1-3, 5, 9", at most `most` items.
QString positionsText(const std::vector<std::int64_t>& positions, std::size_t most = 12) {
  QStringList items;
  for (std::size_t i = 0; i < positions.size();) {
    std::size_t j = i;
    while (j + 1 < positions.size() && positions[j + 1] == positions[j] + 1) ++j;
    if (items.size() == static_cast<qsizetype>(most)) {
      items << QStringLiteral("... (%1 in all)").arg(positions.size());
      break;
    }
    items << (j == i ? QString::number(positions[i]) : QStringLiteral("%1-%2").arg(positions[i]).arg(positions[j]));
    i = j + 1;
  }
  return items.isEmpty() ? QStringLiteral("none") : items.join(QStringLiteral(", "));
}

/// Where two study documents first differ, as "at PATH: A here, B in OTHER".
QString documentDifference(const QString& here, const QString& there, const QString& otherPath) {
  const QJsonObject a = QJsonDocument::fromJson(here.toUtf8()).object();
  const QJsonObject b = QJsonDocument::fromJson(there.toUtf8()).object();
  std::map<QString, std::pair<QJsonValue, QJsonValue>> leaves;
  const std::pair<QJsonValue, QJsonValue> absent{QJsonValue(QJsonValue::Undefined), QJsonValue(QJsonValue::Undefined)};
  for (const auto& [path, value] : jsonLeaves(a, true)) leaves.emplace(path, absent).first->second.first = value;
  for (const auto& [path, value] : jsonLeaves(b, true)) leaves.emplace(path, absent).first->second.second = value;
  for (const auto& [path, values] : leaves)
    if (values.first != values.second)
      return QStringLiteral(" at %1: %2 here, %3 in %4").arg(path, shownJson(values.first, 60), shownJson(values.second, 60), otherPath);
  return QStringLiteral(" (the texts differ from %1's)").arg(otherPath);
}

/// The distinct values, sorted, joined by ", ".
QString joined(const std::set<QString>& values) { return QStringList(values.begin(), values.end()).join(QStringLiteral(", ")); }

/// Checks that the parts of `group` make one complete run, and orders them by shard. Refusals
/// name the input (or the run, for what is missing) and the field.
void checkGroup(Group& group, const QStringList& inputs) {
  const PartRef& first = group.parts.front();
  const QString& firstPath = inputs[static_cast<qsizetype>(first.input)];
  const QString run = runName(group);
  for (const PartRef& ref : group.parts) {
    const PartListing& part = ref.listing;
    const QString& path = inputs[static_cast<qsizetype>(ref.input)];
    if (part.documentText != first.listing.documentText)
      throw InputError(path, QStringLiteral("study_document of %1 differs%2; the shards of a run are computed from one study document")
                                 .arg(run, documentDifference(part.documentText, first.listing.documentText, firstPath)));
    if (part.provenance.codeVersion != first.listing.provenance.codeVersion)
      throw InputError(path, QStringLiteral("code_version '%1' of %2 differs from '%3' in %4; the shards of a run are computed by one build")
                                 .arg(part.provenance.codeVersion, run, first.listing.provenance.codeVersion, firstPath));
    if (part.shardCount != first.listing.shardCount)
      throw InputError(path, QStringLiteral("shard_count %1 of %2 differs from %3 in %4; the shards of a run are one split of it")
                                 .arg(part.shardCount)
                                 .arg(run)
                                 .arg(first.listing.shardCount)
                                 .arg(firstPath));
    if (part.entryCount != first.listing.entryCount)
      throw InputError(path, QStringLiteral("entry_count %1 of %2 differs from %3 in %4; the file was changed by hand")
                                 .arg(part.entryCount)
                                 .arg(run)
                                 .arg(first.listing.entryCount)
                                 .arg(firstPath));
    for (const std::int64_t position : part.positions)
      if (position < 0 || position >= part.entryCount)
        throw InputError(path, QStringLiteral("part %1 of %2 holds position %3 of a run of %4 entries; the file was changed by hand")
                                   .arg(part.id)
                                   .arg(run)
                                   .arg(position)
                                   .arg(part.entryCount));
  }
  // Each shard once, each position once.
  const int shardCount = first.listing.shardCount;
  const std::int64_t entryCount = first.listing.entryCount;
  std::stable_sort(group.parts.begin(), group.parts.end(),
                   [](const PartRef& a, const PartRef& b) { return a.listing.shardIndex < b.listing.shardIndex; });
  std::vector<const PartRef*> owner(static_cast<std::size_t>(entryCount), nullptr);
  std::vector<bool> shardSeen(static_cast<std::size_t>(shardCount) + 1, false);
  for (std::size_t k = 0; k < group.parts.size(); ++k) {
    const PartRef& ref = group.parts[k];
    const PartListing& part = ref.listing;
    const QString& path = inputs[static_cast<qsizetype>(ref.input)];
    if (k > 0 && group.parts[k - 1].listing.shardIndex == part.shardIndex) {
      const PartRef& other = group.parts[k - 1];
      const QString& otherPath = inputs[static_cast<qsizetype>(other.input)];
      const QString where = other.input == ref.input
                                ? QStringLiteral("is in %1 twice (parts %2 and %3)").arg(path).arg(other.listing.id).arg(part.id)
                                : QStringLiteral("is in both %1 and %2").arg(otherPath, path);
      throw InputError(path, QStringLiteral("%1 of %2 (positions %3) %4; each shard's part is merged once")
                                 .arg(shardName(part), run, positionsText(part.positions), where));
    }
    shardSeen[static_cast<std::size_t>(part.shardIndex)] = true;
    std::vector<std::int64_t> overlap;
    const PartRef* other = nullptr;
    for (const std::int64_t position : part.positions) {
      const PartRef*& slot = owner[static_cast<std::size_t>(position)];
      if (slot) {
        other = slot;
        overlap.push_back(position);
      } else {
        slot = &ref;
      }
    }
    if (other)
      throw InputError(path, QStringLiteral("%1 %2 of %3 (%4) %5 also in %6 (%7); the shards were split differently")
                                 .arg(overlap.size() == 1 ? QStringLiteral("position") : QStringLiteral("positions"),
                                      positionsText(overlap), run, shardName(part),
                                      overlap.size() == 1 ? QStringLiteral("is") : QStringLiteral("are"),
                                      inputs[static_cast<qsizetype>(other->input)], shardName(other->listing)));
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t position = 0; position < entryCount; ++position)
    if (!owner[static_cast<std::size_t>(position)]) missing.push_back(position);
  if (!missing.empty()) {
    QStringList absentShards;
    for (int index = 1; index <= shardCount; ++index)
      if (!shardSeen[static_cast<std::size_t>(index)]) absentShards << QStringLiteral("%1/%2").arg(index).arg(shardCount);
    const QString shards = absentShards.isEmpty()
                               ? QString()
                               : QStringLiteral(" (no part of shard %1 among the %2 input(s))")
                                     .arg(absentShards.join(QStringLiteral(", ")))
                                     .arg(inputs.size());
    throw InputError(run, QStringLiteral("%1 %2 of its %3 entries %4 missing%5; merge the files of all %6 shards")
                              .arg(missing.size() == 1 ? QStringLiteral("position") : QStringLiteral("positions"),
                                   positionsText(missing), QString::number(entryCount),
                                   missing.size() == 1 ? QStringLiteral("is") : QStringLiteral("are"), shards)
                              .arg(shardCount));
  }
}

/// The merged run without its entries: the provenance of the parts combined (shard_merge.h).
StoredRun mergedHeader(const Group& group, const QString& command) {
  StoredRun run;
  const PartListing& first = group.parts.front().listing;
  run.study = group.study;
  run.document = QJsonDocument::fromJson(first.documentText.toUtf8()).object();
  run.source = first.source;
  run.seed = group.seed;
  run.mergedFrom = first.shardCount;
  RunProvenance& p = run.provenance;
  p = first.provenance;
  p.command = command;
  p.computeSeconds = 0.0;
  p.threads = 0;
  p.codeDirty = false;
  std::set<QString> hosts, eigen, qt, sqlite, compilers;
  const bool anyEntries = std::any_of(group.parts.begin(), group.parts.end(),
                                      [](const PartRef& ref) { return !ref.listing.positions.empty(); });
  bool timed = false;
  for (const PartRef& ref : group.parts) {
    const RunProvenance& q = ref.listing.provenance;
    p.computeSeconds += q.computeSeconds;
    p.threads = std::max(p.threads, q.threads);
    p.codeDirty = p.codeDirty || q.codeDirty;
    hosts.insert(q.host);
    eigen.insert(q.eigenVersion);
    qt.insert(q.qtVersion);
    sqlite.insert(q.sqliteVersion);
    compilers.insert(q.compiler);
    // A shard that computed none of the run's cases has no times of its own.
    if (anyEntries && ref.listing.positions.empty()) continue;
    p.started = timed ? std::min(p.started, q.started) : q.started;
    p.finished = timed ? std::max(p.finished, q.finished) : q.finished;
    timed = true;
  }
  p.wallSeconds = static_cast<double>(p.started.msecsTo(p.finished)) / 1000.0;
  p.host = joined(hosts);
  p.eigenVersion = joined(eigen);
  p.qtVersion = joined(qt);
  p.sqliteVersion = joined(sqlite);
  p.compiler = joined(compilers);
  return run;
}

}  // namespace

std::vector<MergedRun> mergeShards(const QString& out, const QStringList& inputs, const QString& command) {
  // No file twice, and OUT is none of the inputs.
  std::map<QString, QString> seen;  // canonical path -> as given
  const QString outCanonical = QFileInfo(out).canonicalFilePath();
  for (const QString& input : inputs) {
    const QString canonical = QFileInfo(input).canonicalFilePath();
    if (canonical.isEmpty()) continue;  // missing: refused when opened
    if (canonical == outCanonical)
      throw InputError(input, QStringLiteral("is also the output; db merge writes the complete runs to a file other than the shard files"));
    const auto [it, added] = seen.emplace(canonical, input);
    if (!added) throw InputError(input, QStringLiteral("is given twice (also as %1); each shard file is merged once").arg(it->second));
  }

  // Every part of every input, grouped by run in the order the runs first appear.
  std::vector<std::unique_ptr<RunDatabase>> sources;
  std::vector<Group> groups;
  std::map<std::pair<QString, std::uint64_t>, std::size_t> groupOf;
  for (qsizetype i = 0; i < inputs.size(); ++i) {
    sources.push_back(std::make_unique<RunDatabase>(inputs[i], RunDatabase::Access::shardInput));
    for (PartListing& part : sources.back()->listParts()) {
      const auto key = std::make_pair(part.study, part.seed);
      const auto [it, added] = groupOf.emplace(key, groups.size());
      if (added) groups.push_back({part.study, part.seed, {}});
      groups[it->second].parts.push_back({static_cast<std::size_t>(i), std::move(part)});
    }
  }
  std::vector<StoredRun> headers;
  for (Group& group : groups) {
    checkGroup(group, inputs);
    headers.push_back(mergedHeader(group, command));
  }

  // One transaction over OUT: every run, or (a refusal, a failure) none.
  RunDatabase target(out, RunDatabase::Access::create);
  std::size_t next = 0;
  const std::vector<std::int64_t> ids = target.storeRuns([&]() -> std::optional<StoredRun> {
    if (next == groups.size()) return std::nullopt;
    const Group& group = groups[next];
    StoredRun run = std::move(headers[next]);
    ++next;
    if (const std::optional<std::int64_t> existing = target.findRun(run.document, run.seed, run.provenance.codeVersion))
      throw InputError(out, QStringLiteral("already holds run %1, %2 of the same study document and code version; nothing was merged")
                                .arg(*existing)
                                .arg(runName(group)));
    const std::int64_t entryCount = group.parts.front().listing.entryCount;
    run.cases.resize(static_cast<std::size_t>(entryCount));
    for (const PartRef& ref : group.parts) {
      RunPart part = sources[ref.input]->loadPart(ref.listing.id, true);
      if (part.positions != ref.listing.positions)
        throw InputError(inputs[static_cast<qsizetype>(ref.input)], QStringLiteral("part %1 of %2 changed while it was merged")
                                                                       .arg(ref.listing.id)
                                                                       .arg(runName(group)));
      if (&ref == &group.parts.front()) {
        run.status = part.run.status;
        run.measurement = part.run.measurement;
      }
      for (std::size_t i = 0; i < part.positions.size(); ++i)
        run.cases[static_cast<std::size_t>(part.positions[i])] = std::move(part.run.cases[i]);
    }
    return run;
  });
  std::vector<MergedRun> merged;
  for (std::size_t k = 0; k < groups.size(); ++k)
    merged.push_back({ids[k], groups[k].study, groups[k].seed, groups[k].parts.front().listing.shardCount});
  return merged;
}

}  // namespace koopinv::app
