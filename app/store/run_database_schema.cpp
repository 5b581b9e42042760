// SPDX-License-Identifier: GPL-3.0-or-later
// The run database's file: opening it, the schema and its migrations, the kind of file (complete
// runs or a shard's parts) and the integrity check. Storing and reading runs: run_database.cpp.
#include "app/store/run_database.h"

#include <string>
#include <tuple>

#include <QFileInfo>
#include <QStringList>

#include <sqlite3.h>

#include "common/errors.h"

namespace koopinv::app {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE runs (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  study           TEXT    NOT NULL,
  study_document  TEXT    NOT NULL,   -- the resolved study (JSON): the run can be replayed
  source          TEXT    NOT NULL,   -- "built-in" or the study file's path
  seed            INTEGER NOT NULL,
  status          TEXT    NOT NULL,
  started_at      TEXT    NOT NULL,   -- ISO 8601, UTC
  finished_at     TEXT    NOT NULL,
  wall_seconds    REAL    NOT NULL,
  compute_seconds REAL    NOT NULL,
  threads         INTEGER NOT NULL,
  command         TEXT    NOT NULL,
  code_version    TEXT    NOT NULL,   -- git describe of the build
  code_dirty      INTEGER NOT NULL,   -- 1 when the build's tree had uncommitted changes
  eigen_version   TEXT    NOT NULL,
  qt_version      TEXT    NOT NULL,
  sqlite_version  TEXT    NOT NULL,
  compiler        TEXT    NOT NULL,
  host            TEXT    NOT NULL,
  measurement     TEXT,               -- koopinv identify: the plan's manifest and the measured files' hashes (JSON); NULL when simulated
  merged_from     INTEGER             -- N for a run assembled from N shards (koopinv db merge); NULL when computed in one process
);
CREATE INDEX runs_by_study ON runs (study, started_at);
CREATE TABLE cases (
  id              INTEGER PRIMARY KEY,
  run_id          INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  position        INTEGER NOT NULL,   -- order in the study
  label           TEXT    NOT NULL,   -- "<case>" or "<case> / <reference>"
  overrides       TEXT    NOT NULL,   -- the case as written in the study (JSON)
  method          TEXT    NOT NULL,   -- koopman | stable-inverse | causal-inverse
  status          TEXT    NOT NULL,   -- ok | diverged | identified (measured, nothing tracked)
  experiments     INTEGER NOT NULL,
  rank            INTEGER,            -- NULL for a baseline (no identification)
  threshold       REAL,
  residual        REAL,
  K               BLOB,               -- little-endian IEEE 754 float64, like series.data
  singular_values BLOB,               -- little-endian IEEE 754 float64
  diverged_at     REAL,
  case_label      TEXT    NOT NULL,   -- the case the entry belongs to
  reference       TEXT,               -- the test reference's label; NULL for the default
  design          TEXT,               -- per-basis | shifted; NULL for a baseline
  lambda          REAL,               -- ridge lambda relative to s_1^2; NULL without ridge
  diagnosed       INTEGER NOT NULL DEFAULT 1,  -- 0: stored before the warnings were computed (schema < 4)
  UNIQUE (run_id, position),
  UNIQUE (run_id, label)
);
CREATE TABLE warnings (
  case_id         INTEGER NOT NULL REFERENCES cases (id) ON DELETE CASCADE,
  position        INTEGER NOT NULL,   -- order among the entry's warnings
  code            TEXT    NOT NULL,   -- outputs-zero | rank-below-basis | large-residual | samples-in-transient |
                                      -- disturbance-no-effect | outside-training | ill-determined
  message         TEXT    NOT NULL,   -- what was found and what to change
  PRIMARY KEY (case_id, position)
);
CREATE TABLE metrics (
  run_id          INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  case_id         INTEGER NOT NULL REFERENCES cases (id) ON DELETE CASCADE,
  name            TEXT    NOT NULL,
  value           REAL,               -- NULL when the metric does not apply
  PRIMARY KEY (case_id, name)
);
CREATE INDEX metrics_by_run ON metrics (run_id);
CREATE TABLE series (
  case_id         INTEGER NOT NULL REFERENCES cases (id) ON DELETE CASCADE,
  name            TEXT    NOT NULL,   -- t | y_d | u | y | y_clean | ridge.lambda | ridge.criterion | ridge.residual | ridge.norm
  count           INTEGER NOT NULL,
  data            BLOB    NOT NULL,   -- count little-endian IEEE 754 float64
  PRIMARY KEY (case_id, name)
);
)sql";

/// The parts of a sharded study (koopinv run --shard I/N): in a shard file every run is a part,
/// its cases the entries the shard computed, at their positions in the complete run.
constexpr const char* kPartsTable = R"sql(
CREATE TABLE parts (
  run_id          INTEGER PRIMARY KEY REFERENCES runs (id) ON DELETE CASCADE,
  shard_index     INTEGER NOT NULL,   -- I of --shard I/N, from 1
  shard_count     INTEGER NOT NULL,   -- N
  entry_count     INTEGER NOT NULL,   -- the entries of the complete run
  CHECK (shard_index BETWEEN 1 AND shard_count)
);
)sql";

/// From schema version 1: the entries of a case (one per test reference), the identification
/// design and the ridge lambda. Rows of version 1 are single entries of the per-basis design.
constexpr const char* kMigrationTo2 = R"sql(
ALTER TABLE cases ADD COLUMN case_label TEXT NOT NULL DEFAULT '';
UPDATE cases SET case_label = label;
ALTER TABLE cases ADD COLUMN reference TEXT;
ALTER TABLE cases ADD COLUMN design TEXT;
UPDATE cases SET design = 'per-basis' WHERE method = 'koopman';
ALTER TABLE cases ADD COLUMN lambda REAL;
ALTER TABLE runs ADD COLUMN measurement TEXT;
)sql";

/// From schema version 2: the runs assembled from shards, and the parts of a sharded study
/// (kPartsTable). The runs of version 2 were computed in one process.
constexpr const char* kMigrationTo3 = "ALTER TABLE runs ADD COLUMN merged_from INTEGER;";

/// From schema version 3: each entry's warnings (core/diagnostics.h). The entries of version 3
/// were stored without them: diagnosed 0, "not computed" rather than "none".
constexpr const char* kMigrationTo4 = R"sql(
ALTER TABLE cases ADD COLUMN diagnosed INTEGER NOT NULL DEFAULT 1;
UPDATE cases SET diagnosed = 0;
CREATE TABLE warnings (
  case_id         INTEGER NOT NULL REFERENCES cases (id) ON DELETE CASCADE,
  position        INTEGER NOT NULL,
  code            TEXT    NOT NULL,
  message         TEXT    NOT NULL,
  PRIMARY KEY (case_id, position)
);
)sql";

/// A database problem the user can act on: InputError (exit code 2) naming the file.
[[noreturn]] void refuse(const QString& path, const QString& reason) { throw InputError(path, reason); }

/// Whether `access` opens a file that must exist.
bool mustExist(RunDatabase::Access access) {
  return access != RunDatabase::Access::create && access != RunDatabase::Access::shard;
}

/// The refusals of a file of the wrong kind, at opening and when storing.
const QString kHoldsParts = QStringLiteral(
    "holds the parts of a sharded study (koopinv run --shard); assemble them with "
    "'koopinv db merge OUT.sqlite SHARD...' first");
const QString kHoldsRunsForShard = QStringLiteral(
    "holds complete runs; koopinv run --shard stores its parts in a shard file of their own (--db shard-I.sqlite)");
const QString kHoldsRunsForMerge = QStringLiteral(
    "holds complete runs, not the parts of a sharded study: koopinv db merge assembles the shard files of koopinv run --shard");
const QString kHoldsNoParts = QStringLiteral(
    "holds no parts of a sharded study (koopinv run --shard I/N --db FILE stores them)");

/// Whether the file holds parts, and whether it holds complete runs.
std::pair<bool, bool> fileKind(Connection& db) {
  Statement kind = db.prepare(
      "SELECT EXISTS (SELECT 1 FROM parts), "
      "EXISTS (SELECT 1 FROM runs r WHERE NOT EXISTS (SELECT 1 FROM parts p WHERE p.run_id = r.id))");
  kind.step();
  return {kind.integer(0) != 0, kind.integer(1) != 0};
}
}  // namespace

RunDatabase::RunDatabase(const QString& path, Access access) : path_(path) {
  const QFileInfo info(path);
  if (mustExist(access) && !info.exists())
    refuse(path, QStringLiteral("no such database (koopinv run creates it; --db PATH or KOOPINV_DB choose another)"));
  if (info.exists() && !info.isFile()) refuse(path, QStringLiteral("expected a database file, got a directory or special file"));
  try {
    connection_.emplace(path, mustExist(access) ? Connection::Mode::readWrite : Connection::Mode::readWriteCreate);
  } catch (const DatabaseError& error) {
    refuse(path, QStringLiteral("cannot open or create the database here (%1)").arg(QString::fromUtf8(error.what())));
  }
  try {
    prepareSchema(access);
  } catch (const DatabaseError& error) {
    if (error.code() == SQLITE_NOTADB) refuse(path, QStringLiteral("not an SQLite database (%1)").arg(QString::fromUtf8(error.what())));
    if (error.code() == SQLITE_CORRUPT) refuse(path, QStringLiteral("the database is corrupt (%1)").arg(QString::fromUtf8(error.what())));
    if (error.code() == SQLITE_READONLY || error.code() == SQLITE_CANTOPEN || error.code() == SQLITE_PERM)
      refuse(path, QStringLiteral("cannot write the database here (%1)").arg(QString::fromUtf8(error.what())));
    throw;
  }
}

void RunDatabase::prepareSchema(Access access) {
  Connection& db = *connection_;
  sqlite3_busy_timeout(db.handle(), 60000);
  const auto header = [&] {
    Statement id = db.prepare("PRAGMA application_id");
    id.step();
    Statement version = db.prepare("PRAGMA user_version");
    version.step();
    Statement tables = db.prepare("SELECT count(*) FROM sqlite_master WHERE name NOT LIKE 'sqlite_%'");
    tables.step();
    return std::tuple{static_cast<std::int32_t>(id.integer(0)), static_cast<int>(version.integer(0)), tables.integer(0)};
  };
  auto [applicationId, version, objects] = header();
  // Empty: no application id, no schema version and nothing in it (a new or 0-byte file).
  if (applicationId == 0 && version == 0 && objects == 0) {
    if (mustExist(access)) refuse(path_, QStringLiteral("not a koopinv database (it is empty)"));
    db.execute("PRAGMA journal_mode = WAL");
    Transaction transaction(db);
    std::tie(applicationId, version, objects) = header();  // another process may have been first
    if (applicationId == 0 && version == 0 && objects == 0) {
      db.execute(kSchema);
      db.execute(kPartsTable);
      // Pragmas take no bound parameters; the values are the constants of this class.
      db.execute(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
      db.execute(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
      applicationId = kApplicationId;
      version = kSchemaVersion;
    }
    transaction.commit();
  }
  if (applicationId != kApplicationId) {
    refuse(path_, QStringLiteral("not a koopinv database (application_id 0x%1, expected 0x%2); the file is left as it was")
                      .arg(static_cast<std::uint32_t>(applicationId), 8, 16, QLatin1Char('0'))
                      .arg(static_cast<std::uint32_t>(kApplicationId), 8, 16, QLatin1Char('0')));
  }
  if (version > kSchemaVersion) {
    refuse(path_, QStringLiteral("schema version %1 is newer than this koopinv's (%2): use a newer koopinv")
                      .arg(version)
                      .arg(kSchemaVersion));
  }
  if (version < 1) refuse(path_, QStringLiteral("unknown koopinv schema version %1").arg(version));
  // The migrations from version v to the current one, all in one transaction with the version
  // bump: a failed or interrupted migration leaves the file at version v.
  if (version < kSchemaVersion) {
    Transaction transaction(db);
    {
      Statement current = db.prepare("PRAGMA user_version");
      current.step();
      version = static_cast<int>(current.integer(0));  // another process may have migrated it meanwhile
    }
    if (version == 1) db.execute(kMigrationTo2);
    if (version <= 2) {
      db.execute(kMigrationTo3);
      db.execute(kPartsTable);
    }
    if (version <= 3) db.execute(kMigrationTo4);
    db.execute(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
    transaction.commit();
  }
  db.execute("PRAGMA foreign_keys = ON");
  checkKind(access);
}

void RunDatabase::checkKind(Access access) {
  const auto [parts, runs] = fileKind(*connection_);
  switch (access) {
    case Access::create:
    case Access::existing:
      if (parts) refuse(path_, kHoldsParts);
      break;
    case Access::shard:
      if (runs) refuse(path_, kHoldsRunsForShard);
      break;
    case Access::shardInput:
      if (runs) refuse(path_, kHoldsRunsForMerge);
      if (!parts) refuse(path_, kHoldsNoParts);
      break;
    case Access::inspect:
      break;
  }
}
void RunDatabase::checkStoring(bool part) {
  const auto [parts, runs] = fileKind(*connection_);
  if (!part && parts) refuse(path_, kHoldsParts);
  if (part && runs) refuse(path_, kHoldsRunsForShard);
}

DatabaseCheck RunDatabase::check() {
  Connection& db = *connection_;
  DatabaseCheck result;
  QStringList findings;
  Statement integrity = db.prepare("PRAGMA integrity_check");
  while (integrity.step()) findings << integrity.text(0);
  Statement keys = db.prepare("PRAGMA foreign_key_check");
  while (keys.step()) findings << QStringLiteral("row %1 of %2 refers to a missing %3").arg(keys.integer(1)).arg(keys.text(0), keys.text(2));
  result.integrity = findings == QStringList{QStringLiteral("ok")} ? QStringLiteral("ok") : findings.join(QStringLiteral("; "));
  Statement version = db.prepare("PRAGMA user_version");
  version.step();
  result.schemaVersion = static_cast<int>(version.integer(0));
  Statement runs = db.prepare(
      "SELECT (SELECT count(*) FROM runs WHERE id NOT IN (SELECT run_id FROM parts)), (SELECT count(*) FROM cases), "
      "(SELECT count(*) FROM parts)");
  runs.step();
  result.runs = runs.integer(0);
  result.cases = runs.integer(1);
  result.parts = runs.integer(2);
  return result;
}
}  // namespace koopinv::app
