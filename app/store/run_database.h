// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The run database: every run koopinv completes, in one SQLite file (docs/database.md).
/// Schema version 3:
///
///     runs     (id, study, study_document, source, seed, status, started_at, finished_at,
///               wall_seconds, compute_seconds, threads, command, code_version, code_dirty,
///               eigen_version, qt_version, sqlite_version, compiler, host, measurement,
///               merged_from)
///     cases    (id, run_id -> runs.id, position, label, overrides, method, status,
///               experiments, rank, threshold, residual, K, singular_values, diverged_at,
///               case_label, reference, design, lambda)      one row per (case, reference)
///     metrics  (run_id -> runs.id, case_id -> cases.id, name, value)
///     series   (case_id -> cases.id, name, count, data)   data: count little-endian float64
///     parts    (run_id -> runs.id, shard_index, shard_count, entry_count)
///
/// A file holds complete runs or the parts of a sharded study, never both. In a shard file
/// (koopinv run --shard I/N) every runs row is a part: its parts row says which shard computed
/// it and how many entries the complete run has, and its cases rows are the shard's entries at
/// their positions in the complete run, stored exactly as a complete run's. koopinv db merge
/// assembles the parts into complete runs (shard_merge.h).
///
/// A file of version 1 (no test references, designs or ridge) or 2 (no parts, no merged_from)
/// is migrated to version 3 when it is opened, in one transaction.
///
/// PRAGMA application_id marks the file as koopinv's, PRAGMA user_version is the schema
/// version. A run is stored in one transaction: it is committed whole or not at all (a killed
/// process leaves SQLite's journal, which the next opener rolls back). WAL mode and a busy
/// timeout let several processes store runs in one file at once.

#include <cstdint>
#include <functional>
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
  std::int64_t runs = 0, cases = 0;  ///< complete runs; entries of runs and parts
  std::int64_t parts = 0;            ///< the parts of a sharded study (a shard file)
  bool ok() const { return integrity == QStringLiteral("ok"); }
};

/// One part in a shard file, as koopinv db merge checks it before assembling the runs.
struct PartListing {
  std::int64_t id = 0;  ///< its runs.id in the shard file
  QString study;
  QString documentText;  ///< study_document as stored: parts of one run have byte-equal texts
  QString source;
  std::uint64_t seed = 0;
  RunProvenance provenance;
  int shardIndex = 0, shardCount = 0;
  std::int64_t entryCount = 0;
  std::vector<std::int64_t> positions;  ///< increasing
};

class RunDatabase {
 public:
  static constexpr int kSchemaVersion = 4;
  static constexpr std::int32_t kApplicationId = 0x4B4F4F50;  ///< "KOOP"

  enum class Access {
    create,      ///< create the file and the schema when missing (koopinv run); no shard file
    existing,    ///< the file must exist and be koopinv's (browsing); no shard file
    shard,       ///< like create, for the parts of koopinv run --shard; no file of complete runs
    shardInput,  ///< the file must exist and hold parts (the inputs of koopinv db merge)
    inspect      ///< the file must exist and be koopinv's, of complete runs or parts (db check)
  };

  /// Opens and validates the database. A missing file (for every access but create and shard),
  /// a location that cannot be written, a file that is not SQLite, another application's
  /// database, a newer schema and a file of the wrong kind (parts for create and existing,
  /// complete runs for shard and shardInput, nothing for shardInput) throw InputError naming
  /// the path; the file is left as it was.
  RunDatabase(const QString& path, Access access);

  const QString& path() const { return path_; }

  /// Stores the run in one transaction and returns its id.
  std::int64_t storeRun(const StoredRun& run);
  /// Stores runs in one transaction and returns their ids: calls `next` until it returns no
  /// run, storing each run before asking for the next, so only one run at a time need be in
  /// memory; `next` may read this database. When `next` or storing throws, nothing is stored.
  std::vector<std::int64_t> storeRuns(const std::function<std::optional<StoredRun>()>& next);
  /// Stores a shard's part of a run in one transaction and returns its id.
  std::int64_t storePart(const RunPart& part);

  /// The newest complete run with exactly this resolved study document (as stored), seed and
  /// code version (koopinv run --resume).
  std::optional<std::int64_t> findRun(const QJsonObject& studyDocument, std::uint64_t seed, const QString& codeVersion);
  /// The newest part with exactly this study document, seed, code version and shard.
  std::optional<std::int64_t> findPart(const QJsonObject& studyDocument, std::uint64_t seed, const QString& codeVersion,
                                       int shardIndex, int shardCount);

  std::vector<RunListing> listRuns(const RunFilter& filter);
  /// The stored run; its series too when `withSeries`. Unknown ids throw InputError.
  StoredRun loadRun(std::int64_t id, bool withSeries);
  /// The parts in the file, in the order they were stored.
  std::vector<PartListing> listParts();
  /// The stored part; its series too when `withSeries`. Unknown ids throw InputError.
  RunPart loadPart(std::int64_t id, bool withSeries);
  /// Deletes the runs in one transaction; when one id is unknown nothing is deleted.
  void deleteRuns(const std::vector<std::int64_t>& ids);
  DatabaseCheck check();

 private:
  void prepareSchema(Access access);
  /// Refuses a file of the wrong kind for `access`.
  void checkKind(Access access);
  /// Inside the transaction of a store: refuses when the file has become of the other kind
  /// (another process stored parts into a file of runs, or runs into a shard file, first).
  void checkStoring(bool part);
  bool runExists(std::int64_t id);
  /// Inserts the run's rows (in the caller's transaction); `positions` are its entries' positions,
  /// 0..E-1 when null.
  std::int64_t insertRun(const StoredRun& run, const std::vector<std::int64_t>* positions);
  StoredRun loadStored(std::int64_t id, bool withSeries, std::vector<std::int64_t>* positions);

  QString path_;
  std::optional<Connection> connection_;
};

}  // namespace koopinv::app
