// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files, the round trip: what is stored comes back to the bit,
// entries of test references, designs, ridge paths and baselines too, files of schema versions 1
// and 2 are migrated in one transaction and keep their runs, and K keeps a signed zero and
// non-finite values. Files are
// inspected with SQLite's own C API, through connections of their own, as another program would
// see them (run_database_test.h).

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonObject>

#include <sqlite3.h>

#include "app/store/run_database.h"
#include "tests/app/store/run_database_test.h"

namespace koopinv::app::run_database_testing {
namespace {

// 1. Round trip ---------------------------------------------------------------------------------

TEST_F(RunDatabaseTest, EveryStoredFieldComesBackToTheBit) {
  StoredRun run = computedRun(QStringLiteral("paper-monte-carlo"), 9223372036854775807ULL);  // the largest seed
  ASSERT_EQ(run.cases.size(), 3u);
  RunProvenance& p = run.provenance;
  p.finished = QDateTime(QDate(2025, 12, 12), QTime(13, 13, 15, 7), Qt::OffsetFromUTC, 3600);  // not UTC
  p.wallSeconds = 0.1 + 0.2;
  p.computeSeconds = 5e-324;
  p.threads = 7;
  p.command = QStringLiteral("koopinv run 'päper, \"x\"' --seeds 1-3");
  p.codeVersion = QStringLiteral("v0.1-3-gabcdef");
  p.codeDirty = true;
  p.host = QStringLiteral("höst");
  run.status = QStringLiteral("diverged");  // not the default

  // Awkward numbers in the series of case 0, in K and in the singular values.
  const double awkward[] = {-0.0, 1e-300, 4.9406564584124654e-324, 2.225073858507201e-309,
                            std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                            0.1 + 0.2, std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN()};
  Tracking& t = run.cases[0].result.tracking;
  for (const SeriesField& field : kTrackingSeries)
    for (Eigen::Index i = 0; i < 9; ++i) (t.*field.values)(i + 3) = awkward[(i + (&field - kTrackingSeries.data())) % 9];
  Eigen::VectorXd& K = run.cases[0].result.fit.K;
  for (Eigen::Index i = 0; i < 6; ++i) K(i) = awkward[i + 1];  // finite and not -0.0: see the test below
  run.cases[0].result.fit.singularValues(41) = 4.9406564584124654e-324;
  // A sample metric that does not apply.
  run.cases[1].result.tracking.metrics->sampleMaxAbsError = std::nan("");
  // A diverged case: status, time, no metrics, the series up to the divergence.
  CaseResult& diverged = run.cases[2].result;
  diverged.label = "M=10, \"diverged\" ü";
  diverged.status = CaseStatus::diverged;
  diverged.tracking.diverged = true;
  diverged.tracking.divergedAt = 12.345678901234567;
  diverged.tracking.metrics.reset();
  for (const SeriesField& field : kTrackingSeries) diverged.tracking.*field.values = (diverged.tracking.*field.values).head(1235).eval();

  RunDatabase db(file(), RunDatabase::Access::create);
  const std::int64_t id = db.storeRun(run);
  EXPECT_GT(id, 0);
  const StoredRun loaded = db.loadRun(id, true);
  EXPECT_EQ(loaded.id, id);
  expectSameRun(run, loaded, true);
  EXPECT_EQ(loaded.provenance.finished.timeSpec(), Qt::UTC);
  EXPECT_TRUE(std::isnan(loaded.cases[1].result.tracking.metrics->sampleMaxAbsError));
  EXPECT_EQ(loaded.cases[2].result.status, CaseStatus::diverged);
  EXPECT_FALSE(loaded.cases[2].result.tracking.metrics.has_value());

  // Without series: the same run, series empty. And a fresh connection reads the same.
  expectSameRun(run, db.loadRun(id, false), false);
  expectSameRun(run, RunDatabase(file(), RunDatabase::Access::existing).loadRun(id, true), true);
}

// Entries of test references, the shifted design, ridge paths and baselines (K, rank, threshold,
// residual and singular values NULL in the file) come back as they were.
TEST_F(RunDatabaseTest, EntriesDesignsRidgePathsAndBaselinesComeBack) {
  const StoredRun run = computedRun(QStringLiteral("generalization"), 1);
  ASSERT_EQ(run.cases.size(), 27u);
  RunDatabase db(file(), RunDatabase::Access::create);
  const std::int64_t id = db.storeRun(run);
  const StoredRun loaded = db.loadRun(id, true);
  expectSameRun(run, loaded, true);
  RawFile raw(file());
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE method = 'stable-inverse' AND K IS NULL AND rank IS NULL "
                        "AND singular_values IS NULL AND design IS NULL AND experiments = 0"), 3);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE method = 'causal-inverse' AND status = 'diverged'"), 3);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE design = 'shifted' AND experiments = 3"), 6);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE lambda > 0"), 6);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE name = 'ridge.lambda'"), 6);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE label = case_label || ' / ' || reference"), 27);
  // The ridge path is kept without the series too: it belongs to the fit.
  EXPECT_FALSE(db.loadRun(id, false).cases.at(12).result.fit.path.lambda.empty());
}

// A file of schema version 1 (before test references, designs and ridge) is migrated when it is
// opened: its runs read back as single per-basis entries, and new runs are stored beside them.
TEST_F(RunDatabaseTest, AVersionOneFileIsMigratedAndKeepsItsRuns) {
  {
    RawFile v1(file(), true);
    v1.execute(R"sql(PRAGMA journal_mode = WAL;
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
  host            TEXT    NOT NULL
);
CREATE INDEX runs_by_study ON runs (study, started_at);
CREATE TABLE cases (
  id              INTEGER PRIMARY KEY,
  run_id          INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  position        INTEGER NOT NULL,   -- order in the study
  label           TEXT    NOT NULL,
  overrides       TEXT    NOT NULL,   -- the case as written in the study (JSON)
  method          TEXT    NOT NULL,
  status          TEXT    NOT NULL,   -- ok | diverged
  experiments     INTEGER NOT NULL,
  rank            INTEGER,
  threshold       REAL,
  residual        REAL,
  K               BLOB,               -- little-endian IEEE 754 float64, like series.data
  singular_values BLOB,               -- little-endian IEEE 754 float64
  diverged_at     REAL,
  UNIQUE (run_id, position),
  UNIQUE (run_id, label)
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
  name            TEXT    NOT NULL,   -- t | y_d | u | y | y_clean
  count           INTEGER NOT NULL,
  data            BLOB    NOT NULL,   -- count little-endian IEEE 754 float64
  PRIMARY KEY (case_id, name)
);
PRAGMA application_id = 1263488848;
PRAGMA user_version = 1;
INSERT INTO runs VALUES (1, 'paper-nominal', '{"name": "paper-nominal"}', 'built-in', 1, 'ok', '2026-12-12T10:00:00.000Z',
  '2026-12-12T10:00:01.000Z', 1.0, 0.5, 1, 'koopinv run paper-nominal', 'v0.1', 0, '3.4.0', '6.4.2', '3.40.1', 'GCC', 'host');
INSERT INTO cases VALUES (1, 1, 0, 'default', '{}', 'koopman', 'ok', 42, 2, 1e-8, 1.4e-11, X'000000000000F03F', X'000000000000F03F', NULL);
INSERT INTO metrics VALUES (1, 1, 'max_abs_error', 8.7e-12);
)sql");
  }
  RunDatabase db(file(), RunDatabase::Access::existing);
  EXPECT_EQ(db.check().schemaVersion, RunDatabase::kSchemaVersion);  // through version 2, in one transaction
  EXPECT_TRUE(db.check().ok());
  const StoredRun old = db.loadRun(1, true);
  ASSERT_EQ(old.cases.size(), 1u);
  const CaseResult& c = old.cases[0].result;
  EXPECT_EQ(c.caseLabel, "default");
  EXPECT_EQ(c.reference, "");
  EXPECT_EQ(c.design, Design::per_basis);
  EXPECT_EQ(c.fit.lambda, 0.0);
  EXPECT_EQ(c.fit.K, Eigen::VectorXd::Ones(1));
  EXPECT_EQ(c.tracking.metrics->maxAbsError, 8.7e-12);
  const std::int64_t id = db.storeRun(computedRun(QStringLiteral("paper-nominal"), 1));
  EXPECT_EQ(id, 2);
  RawFile raw(file());
  EXPECT_EQ(raw.integer("PRAGMA user_version"), RunDatabase::kSchemaVersion);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE design = 'per-basis' AND case_label = label"), 2);
}

// A file of schema version 2 (before the parts of sharded studies) is migrated when it is opened:
// its rows are the rows a run stored today has, copied into the tables of version 2, and after
// the migration every row reads back unchanged, byte for byte, in tables of the same columns as
// a new file's.
TEST_F(RunDatabaseTest, AVersionTwoFileIsMigratedAndKeepsItsRowsByteForByte) {
  const StoredRun run = computedRun(QStringLiteral("generalization"), 3);
  {
    RunDatabase today(file("today.sqlite"), RunDatabase::Access::create);
    today.storeRun(run);
    today.storeRun(handMadeRun(QStringLiteral("hand"), utc(1765541594123), 2));
  }
  {
    RawFile v2(file(), true);
    v2.execute("PRAGMA journal_mode = WAL");
    v2.execute(kVersion2Schema);
    v2.execute("PRAGMA application_id = 1263488848; PRAGMA user_version = 2;");
    v2.real("ATTACH ?2 AS today", 0, file("today.sqlite"));
    v2.execute(
        "INSERT INTO runs SELECT id, study, study_document, source, seed, status, started_at, finished_at, wall_seconds, "
        "compute_seconds, threads, command, code_version, code_dirty, eigen_version, qt_version, sqlite_version, compiler, "
        "host, measurement FROM today.runs; "
        "INSERT INTO cases SELECT id, run_id, position, label, overrides, method, status, experiments, rank, threshold, "
        "residual, K, singular_values, diverged_at, case_label, reference, design, lambda FROM today.cases; "
        "INSERT INTO metrics SELECT * FROM today.metrics; "
        "INSERT INTO series SELECT * FROM today.series; DETACH today;");
  }
  ASSERT_EQ(RawFile(file()).integer("SELECT count(*) FROM series"), RawFile(file("today.sqlite")).integer("SELECT count(*) FROM series"));

  RunDatabase db(file(), RunDatabase::Access::existing);
  EXPECT_EQ(db.check().schemaVersion, RunDatabase::kSchemaVersion);  // through versions 3 and 4, in one transaction
  EXPECT_TRUE(db.check().ok());
  EXPECT_EQ(db.check().parts, 0);
  const StoredRun old = db.loadRun(1, true);
  expectSameRun(run, old, true);
  EXPECT_EQ(old.mergedFrom, 0);
  // A file of version 2 holds no warnings: its entries are marked as not diagnosed, not as clean.
  ASSERT_FALSE(run.cases.front().result.warnings.empty());  // the sine-trained case warns today
  for (const StoredCase& c : old.cases) {
    EXPECT_FALSE(c.diagnosed);
    EXPECT_TRUE(c.result.warnings.empty());
  }

  RawFile raw(file());
  EXPECT_EQ(raw.integer("PRAGMA user_version"), RunDatabase::kSchemaVersion);
  raw.real("ATTACH ?2 AS today", 0, file("today.sqlite"));
  // Today's rows as a file of version 2 would hold them after the migration.
  raw.execute("UPDATE today.cases SET diagnosed = 0; DELETE FROM today.warnings;");
  for (const char* table : {"runs", "cases", "metrics", "series", "parts", "warnings"}) {
    SCOPED_TRACE(table);
    const std::string name = table;
    // The same rows, value for value: texts and blobs compared byte for byte.
    EXPECT_EQ(raw.integer(("SELECT count(*) FROM " + name).c_str()), raw.integer(("SELECT count(*) FROM today." + name).c_str()));
    EXPECT_EQ(raw.integer(("SELECT count(*) FROM (SELECT * FROM " + name + " EXCEPT SELECT * FROM today." + name + ")").c_str()), 0);
    // The same columns in the same order, of the same types, constraints and defaults.
    const std::int64_t columns = raw.integer(("SELECT count(*) FROM pragma_table_info('" + name + "', 'today')").c_str());
    EXPECT_GT(columns, 0);
    EXPECT_EQ(raw.integer(("SELECT count(*) FROM pragma_table_info('" + name + "') a JOIN pragma_table_info('" + name +
                           "', 'today') b ON a.cid = b.cid AND a.name = b.name AND a.type = b.type AND a.\"notnull\" = b.\"notnull\" "
                           "AND a.dflt_value IS b.dflt_value AND a.pk = b.pk").c_str()),
              columns);
  }
  EXPECT_EQ(raw.integer("SELECT count(*) FROM runs WHERE merged_from IS NULL"), 2);

  // It holds complete runs: new runs are stored beside them, parts are refused.
  EXPECT_EQ(db.storeRun(handMadeRun(QStringLiteral("new"), utc(0), 1)), 3);
  EXPECT_THROW(db.storePart(handMadeParts(QStringLiteral("new"), utc(0), 2).front()), InputError);
}

// The migration is one transaction: when a step fails (here a table of the user's own named
// parts), the file stays at version 2 with none of the steps done.
TEST_F(RunDatabaseTest, AMigrationThatFailsLeavesTheFileAtItsVersion) {
  {
    RawFile v2(file(), true);
    v2.execute(kVersion2Schema);
    v2.execute("PRAGMA application_id = 1263488848; PRAGMA user_version = 2; CREATE TABLE parts (note TEXT);");
  }
  EXPECT_THROW(RunDatabase(file(), RunDatabase::Access::existing), DatabaseError);
  RawFile raw(file());
  EXPECT_EQ(raw.integer("PRAGMA user_version"), 2);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'merged_from'"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM pragma_table_info('parts')"), 1);
}

// K and the singular values are numbers like the series: -0.0 keeps its sign and a non-finite
// value stays non-finite (it must not come back as a plausible 0).
TEST_F(RunDatabaseTest, SignedZeroAndNonFiniteValuesInKComeBack) {
  StoredRun run = handMadeRun(QStringLiteral("edge"), utc(0), 1);
  Eigen::VectorXd& K = run.cases[0].result.fit.K;
  K << -0.0, std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity();
  run.cases[0].result.fit.singularValues(2) = std::numeric_limits<double>::infinity();
  RunDatabase db(file(), RunDatabase::Access::create);
  const CaseResult c = db.loadRun(db.storeRun(run), false).cases[0].result;
  const Eigen::VectorXd& loaded = c.fit.K;
  ASSERT_EQ(loaded.size(), 3);
  EXPECT_TRUE(sameBits(loaded(0), -0.0)) << "K(0) = -0.0 came back as " << loaded(0);
  EXPECT_TRUE(std::isnan(loaded(1))) << "K(1) = NaN came back as " << loaded(1);
  EXPECT_EQ(loaded(2), -std::numeric_limits<double>::infinity()) << "K(2) = -inf came back as " << loaded(2);
  EXPECT_EQ(c.fit.singularValues(2), std::numeric_limits<double>::infinity()) << "came back as " << c.fit.singularValues(2);
}

}  // namespace
}  // namespace koopinv::app::run_database_testing
