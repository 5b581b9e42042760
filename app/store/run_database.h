// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The run database: every run koopinv completes, in one SQLite file (docs/database.md).
/// Schema version 2:
///
///     runs     (id, study, study_document, source, seed, status, started_at, finished_at,
///               wall_seconds, compute_seconds, threads, command, code_version, code_dirty,
///               eigen_version, qt_version, sqlite_version, compiler, host, measurement)
///     cases    (id, run_id -> runs.id, position, label, overrides, method, status,
///               experiments, rank, threshold, residual, K, singular_values, diverged_at,
///               case_label, reference, design, lambda)      one row per (case, reference)
///     metrics  (run_id -> runs.id, case_id -> cases.id, name, value)
///     series   (case_id -> cases.id, name, count, data)   data: count little-endian float64
///
/// A version 1 file (no test references, designs or ridge) is migrated to version 2 when it is
/// opened, in one transaction.
///
/// PRAGMA application_id marks the file as koopinv's, PRAGMA user_version is the schema
/// version. A run is stored in one transaction: it is committed whole or not at all (a killed
/// process leaves SQLite's journal, which the next opener rolls back). WAL mode and a busy
/// timeout let several processes store runs in one file at once.

#include <cstdint>
#include <optional>
#include <vector>

#include <QDateTime>
#include <QJsonObject>
#include <QString>

#include "app/store/sqlite.h"
#include "app/store/stored_run.h"
#include "core/study.h"

namespace koopinv::app {

/// One line of `runs list`.
struct RunListing {
  std::int64_t id = 0;
  QDateTime started;
  QString study;
  std::uint64_t seed = 0;
  QString status;
  std::vector<std::pair<QString, double>> headline;  ///< (case label, max_abs_error)
};

struct RunFilter {
  std::optional<QString> study;
  std::optional<QDateTime> since;
  std::optional<int> limit;
};

struct DatabaseCheck {
  QString integrity;  ///< "ok" or SQLite's findings
  int schemaVersion = 0;
  std::int64_t runs = 0, cases = 0;
  bool ok() const { return integrity == QStringLiteral("ok"); }
};

class RunDatabase {
 public:
  static constexpr int kSchemaVersion = 2;
  static constexpr std::int32_t kApplicationId = 0x4B4F4F50;  ///< "KOOP"

  enum class Access {
    create,   ///< create the file and the schema when missing (koopinv run)
    existing  ///< the file must exist and be koopinv's (browsing)
  };

  /// Opens and validates the database. A missing file (for `existing`), a location that cannot
  /// be written, a file that is not SQLite, another application's database or a newer schema
  /// throw InputError naming the path; the file is left as it was.
  RunDatabase(const QString& path, Access access);

  const QString& path() const { return path_; }

  /// Stores the run in one transaction and returns its id.
  std::int64_t storeRun(const StoredRun& run);

  std::vector<RunListing> listRuns(const RunFilter& filter);
  /// The stored run; its series too when `withSeries`. Unknown ids throw InputError.
  StoredRun loadRun(std::int64_t id, bool withSeries);
  /// Deletes the runs in one transaction; when one id is unknown nothing is deleted.
  void deleteRuns(const std::vector<std::int64_t>& ids);
  DatabaseCheck check();

 private:
  void prepareSchema(Access access);
  bool runExists(std::int64_t id);

  QString path_;
  std::optional<Connection> connection_;
};

}  // namespace koopinv::app
