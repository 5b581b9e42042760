// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file stored_run.h
/// A run as the database stores it: the study document it was run from, its results per entry
/// (case, test reference), and where and with what it was computed. The one conversion from a
/// computed run (run/run_executor.h) to a stored run is storedRun; the share of a run computed
/// by one shard of a sharded study (koopinv run --shard I/N) is a RunPart, made by storedPart.

#include <chrono>
#include <cstdint>
#include <vector>

#include <QDateTime>
#include <QJsonObject>
#include <QString>

#include "app/run/run_executor.h"
#include "common/provenance.h"
#include "core/study.h"

namespace koopinv::app {


/// The environment of this process (versions, host), without times and command.
RunProvenance currentProvenance();

struct StoredCase {
  QJsonObject overrides;  ///< the case as written in the study's "cases"
  CaseResult result;      ///< series are empty when loaded without them
  /// false for an entry stored before koopinv computed warnings (schema < 4): its warnings are
  /// unknown, not none.
  bool diagnosed = true;
};

/// A run as stored. Plain value.
struct StoredRun {
  std::int64_t id = 0;
  QString study;
  QJsonObject document;  ///< the resolved study
  QString source;
  std::uint64_t seed = 1;
  QString status = QStringLiteral("ok");
  RunProvenance provenance;
  /// koopinv identify: the plan's manifest and the measured files with their SHA-256; empty for
  /// a simulated run.
  QJsonObject measurement;
  /// The number of shards a run was assembled from (koopinv db merge); 0 for a run computed in
  /// one process.
  int mergedFrom = 0;
  std::vector<StoredCase> cases;
};

/// A shard's share of one run (study, seed): the entries of the cases the shard computed.
struct RunPart {
  StoredRun run;                        ///< study, document, source, seed, provenance; cases = this part's entries
  std::vector<std::int64_t> positions;  ///< each entry's position in the complete run, increasing
  std::int64_t entryCount = 0;          ///< the entries of the complete run
  int shardIndex = 0, shardCount = 0;   ///< I and N of --shard I/N (1-based I)
};

/// A clock reading as a UTC date, to the millisecond (the precision the database stores).
QDateTime utcTime(std::chrono::system_clock::time_point time);

/// The stored form of a computed run: its results with the resolved study document of
/// run.study, the case overrides as written (empty for the points of a sweep, which are derived
/// from the stored study), the series dropped where the study does not keep them
/// (store_series), the run's times and `environment` (versions, host, threads, command).
StoredRun storedRun(const RunResult& run, const RunProvenance& environment);

/// The part of a run computed by shard `shardIndex` of `shardCount`: `run` holds only the
/// shard's cases (run.caseOf and run.referenceOf give each entry's case index in
/// run.study->study.cases and its test reference). The positions are those of the complete run,
/// computed from the loaded study: testReferences(spec).size() entries per case, in case order.
/// The series are dropped and the overrides kept as storedRun does. A shard that computed none
/// of a run's cases gives a part without entries.
RunPart storedPart(const RunResult& run, const RunProvenance& environment, int shardIndex, int shardCount);

}  // namespace koopinv::app
