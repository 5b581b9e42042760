// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file stored_run.h
/// A run as the database stores it: the study document it was run from, its results per entry
/// (case, test reference), and where and with what it was computed. The one conversion from a
/// computed run (run/run_executor.h) to a stored run is storedRun.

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
  std::vector<StoredCase> cases;
};

/// A clock reading as a UTC date, to the millisecond (the precision the database stores).
QDateTime utcTime(std::chrono::system_clock::time_point time);

/// The stored form of a computed run: its results with the resolved study document of
/// run.study, the case overrides as written (empty for the points of a sweep, which are derived
/// from the stored study), the series dropped where the study does not keep them
/// (store_series), the run's times and `environment` (versions, host, threads, command).
StoredRun storedRun(const RunResult& run, const RunProvenance& environment);

}  // namespace koopinv::app
