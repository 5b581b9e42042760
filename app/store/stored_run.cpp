// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/store/stored_run.h"

#include <QJsonArray>
#include <QSysInfo>

#include <Eigen/Core>

#include "app/store/sqlite.h"
#include "common/version.h"

namespace koopinv::app {

RunProvenance currentProvenance() {
  RunProvenance p;
  p.codeVersion = codeVersion();
  p.codeDirty = codeDirty();
  p.eigenVersion = QStringLiteral("%1.%2.%3").arg(EIGEN_WORLD_VERSION).arg(EIGEN_MAJOR_VERSION).arg(EIGEN_MINOR_VERSION);
  p.qtVersion = QString::fromLatin1(qVersion());
  p.sqliteVersion = sqliteVersion();
  p.compiler = QStringLiteral("GCC " __VERSION__);
  p.host = QSysInfo::machineHostName();
  return p;
}

QDateTime utcTime(std::chrono::system_clock::time_point time) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(time.time_since_epoch());
  return QDateTime::fromMSecsSinceEpoch(ms.count(), Qt::UTC);
}

StoredRun storedRun(const RunResult& run, const RunProvenance& environment) {
  StoredRun stored;
  const LoadedStudy& loaded = *run.study;
  stored.study = QString::fromStdString(loaded.study.name);
  stored.document = loaded.resolved;
  stored.source = loaded.source;
  stored.seed = run.seed;
  stored.provenance = environment;
  stored.provenance.started = utcTime(run.started);
  stored.provenance.finished = utcTime(run.finished);
  stored.provenance.wallSeconds = std::chrono::duration<double>(run.finished - run.started).count();
  stored.provenance.computeSeconds = run.computeSeconds;
  const QJsonArray cases = loaded.resolved[QStringLiteral("cases")].toArray();
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    // The overrides as written; the points of a sweep are derived from the stored study.
    const std::size_t caseIndex = run.caseOf[i];
    QJsonObject overrides = caseIndex < static_cast<std::size_t>(cases.size()) && !loaded.resolved.contains(QStringLiteral("sweep"))
                                ? cases[static_cast<qsizetype>(caseIndex)].toObject()
                                : QJsonObject{};
    overrides.remove(QStringLiteral("label"));
    StoredCase c{overrides, run.cases[i]};
    if (!loaded.storeSeries[caseIndex])
      for (const SeriesField& field : kTrackingSeries) (c.result.tracking.*field.values).resize(0);
    stored.cases.push_back(std::move(c));
  }
  return stored;
}

RunPart storedPart(const RunResult& run, const RunProvenance& environment, int shardIndex, int shardCount) {
  RunPart part;
  part.run = storedRun(run, environment);
  part.shardIndex = shardIndex;
  part.shardCount = shardCount;
  // The position of each case's first entry in the complete run.
  const std::vector<CaseSpec>& cases = run.study->study.cases;
  std::vector<std::int64_t> first(cases.size());
  for (std::size_t c = 0; c < cases.size(); ++c) {
    first[c] = part.entryCount;
    part.entryCount += static_cast<std::int64_t>(testReferences(cases[c]).size());
  }
  for (std::size_t i = 0; i < run.cases.size(); ++i)
    part.positions.push_back(first[run.caseOf[i]] + static_cast<std::int64_t>(run.referenceOf[i]));
  return part;
}

}  // namespace koopinv::app
