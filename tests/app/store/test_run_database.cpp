// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files in temporary directories: what is stored comes back to
// the bit, foreign and newer files are refused and left alone, a run is one transaction, and
// deleting, listing and concurrent connections work. Files are inspected with SQLite's own C
// API, through connections of their own, as another program would see them.

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/files.h"

#include "tests/support/raw_sqlite_file.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QTemporaryDir>

#include <sqlite3.h>

#include "app/store/run_database.h"
#include "app/study/study_file.h"

namespace koopinv::app {
namespace {

using koopinv::testing::fileBytes;
using koopinv::testing::writeFile;

using testing::RawFile;

/// The rows of every table, for "nothing else changed".
struct TableCounts {
  std::int64_t runs, cases, metrics, series;
  bool operator==(const TableCounts&) const = default;
};

TableCounts tableCounts(const QString& path) {
  RawFile file(path, true);
  return {file.integer("SELECT count(*) FROM runs"), file.integer("SELECT count(*) FROM cases"),
          file.integer("SELECT count(*) FROM metrics"), file.integer("SELECT count(*) FROM series")};
}

/// The rows that belong to run `id` in each table.
TableCounts rowsOfRun(const QString& path, std::int64_t id) {
  RawFile file(path, true);
  return {file.integer("SELECT count(*) FROM runs WHERE id = ?1", id),
          file.integer("SELECT count(*) FROM cases WHERE run_id = ?1", id),
          file.integer("SELECT count(*) FROM metrics WHERE run_id = ?1", id),
          file.integer("SELECT count(*) FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = ?1", id)};
}

template <typename Derived>
bool sameBits(const Eigen::DenseBase<Derived>& a, const Eigen::DenseBase<Derived>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.derived().data(), b.derived().data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

QDateTime utc(std::int64_t msecsSinceEpoch) { return QDateTime::fromMSecsSinceEpoch(msecsSinceEpoch, Qt::UTC); }

/// A run of a built-in study, its cases computed with runCase as `koopinv run` computes them.
StoredRun computedRun(const QString& name, std::uint64_t seed) {
  const LoadedStudy loaded = loadStudy(name);
  StoredRun run;
  run.study = QString::fromStdString(loaded.study.name);
  run.document = loaded.resolved;
  run.source = loaded.source;
  run.seed = seed;
  run.provenance = currentProvenance();
  run.provenance.started = utc(1765541594123);
  run.provenance.finished = utc(1765541595001);
  const QJsonArray cases = loaded.resolved[QStringLiteral("cases")].toArray();
  for (std::size_t i = 0; i < loaded.study.cases.size(); ++i)
    for (CaseResult& entry : runCase(loaded.study.cases[i], seed))
      run.cases.push_back({cases[static_cast<qsizetype>(i)].toObject(), std::move(entry)});
  return run;
}

/// A small run made by hand: `cases` cases of 4 samples, started at `started`.
StoredRun handMadeRun(const QString& study, const QDateTime& started, int cases = 2) {
  StoredRun run;
  run.study = study;
  run.document = QJsonObject{{QStringLiteral("name"), study}};
  run.source = QStringLiteral("built-in");
  run.provenance.started = started;
  run.provenance.finished = started.addMSecs(250);
  for (int i = 0; i < cases; ++i) {
    CaseResult c;
    c.label = "case " + std::to_string(i);
    c.experiments = 3;
    c.fit.K = Eigen::VectorXd::Constant(3, 0.5 + i);
    c.fit.singularValues = Eigen::VectorXd::LinSpaced(3, 3.0, 1.0);
    c.fit.rank = 3;
    c.fit.threshold = 1e-8;
    for (const SeriesField& field : kTrackingSeries) c.tracking.*field.values = Eigen::RowVectorXd::LinSpaced(4, i, i + 1.0);
    c.tracking.metrics = TrackingMetrics{0.125 * (i + 1), 0.1, 0.2, 0.3, 0.4};
    run.cases.push_back({QJsonObject{{QStringLiteral("position"), i}}, c});
  }
  return run;
}

/// Every stored field of `b` equals `a`'s, doubles to the bit; series too when `withSeries`.
void expectSameRun(const StoredRun& a, const StoredRun& b, bool withSeries) {
  EXPECT_EQ(b.study, a.study);
  EXPECT_EQ(b.document, a.document);
  EXPECT_EQ(b.source, a.source);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.status, a.status);
  const RunProvenance &p = a.provenance, &q = b.provenance;
  EXPECT_EQ(q.started, p.started);  // same instant, to the millisecond
  EXPECT_EQ(q.finished, p.finished);
  EXPECT_EQ(q.started.toMSecsSinceEpoch(), p.started.toMSecsSinceEpoch());
  EXPECT_EQ(q.finished.toMSecsSinceEpoch(), p.finished.toMSecsSinceEpoch());
  EXPECT_TRUE(sameBits(q.wallSeconds, p.wallSeconds));
  EXPECT_TRUE(sameBits(q.computeSeconds, p.computeSeconds));
  EXPECT_EQ(q.threads, p.threads);
  EXPECT_EQ(q.command, p.command);
  EXPECT_EQ(q.codeVersion, p.codeVersion);
  EXPECT_EQ(q.codeDirty, p.codeDirty);
  EXPECT_EQ(q.eigenVersion, p.eigenVersion);
  EXPECT_EQ(q.qtVersion, p.qtVersion);
  EXPECT_EQ(q.sqliteVersion, p.sqliteVersion);
  EXPECT_EQ(q.compiler, p.compiler);
  EXPECT_EQ(q.host, p.host);
  ASSERT_EQ(b.cases.size(), a.cases.size());
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    SCOPED_TRACE("case " + a.cases[i].result.label);
    const CaseResult &x = a.cases[i].result, &y = b.cases[i].result;
    EXPECT_EQ(b.cases[i].overrides, a.cases[i].overrides);
    EXPECT_EQ(y.label, x.label);
    EXPECT_EQ(y.caseLabel, x.caseLabel);
    EXPECT_EQ(y.reference, x.reference);
    EXPECT_EQ(y.method, x.method);
    EXPECT_EQ(y.design, x.design);
    EXPECT_TRUE(sameBits(y.fit.lambda, x.fit.lambda));
    EXPECT_EQ(y.fit.path.lambda, x.fit.path.lambda);
    EXPECT_EQ(y.fit.path.criterion, x.fit.path.criterion);
    EXPECT_EQ(y.fit.path.residual, x.fit.path.residual);
    EXPECT_EQ(y.fit.path.norm, x.fit.path.norm);
    EXPECT_EQ(y.status, x.status);
    EXPECT_EQ(y.experiments, x.experiments);
    EXPECT_EQ(y.fit.rank, x.fit.rank);
    EXPECT_TRUE(sameBits(y.fit.threshold, x.fit.threshold));
    EXPECT_TRUE(sameBits(y.fit.residual, x.fit.residual));
    EXPECT_TRUE(sameBits(y.fit.K, x.fit.K));
    EXPECT_TRUE(sameBits(y.fit.singularValues, x.fit.singularValues));
    EXPECT_EQ(y.tracking.diverged, x.tracking.diverged);
    if (x.tracking.diverged) {
      EXPECT_TRUE(sameBits(y.tracking.divergedAt, x.tracking.divergedAt));
    }
    ASSERT_EQ(y.tracking.metrics.has_value(), x.tracking.metrics.has_value());
    if (x.tracking.metrics) {
      for (const MetricField& field : kTrackingMetrics) {
        const double u = (*x.tracking.metrics).*field.value, v = (*y.tracking.metrics).*field.value;
        EXPECT_TRUE(std::isnan(u) ? std::isnan(v) : sameBits(u, v)) << field.name << ": " << u << " came back as " << v;
      }
    }
    for (const SeriesField& field : kTrackingSeries) {
      if (withSeries) {
        EXPECT_TRUE(sameBits(y.tracking.*field.values, x.tracking.*field.values)) << field.name;
      } else {
        EXPECT_EQ((y.tracking.*field.values).size(), 0) << field.name;
      }
    }
  }
}

class RunDatabaseTest : public ::testing::Test {
 protected:
  QString file(const char* name = "runs.sqlite") const { return dir_.filePath(QString::fromLatin1(name)); }

 private:
  QTemporaryDir dir_;
};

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
  EXPECT_EQ(db.check().schemaVersion, 2);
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
  EXPECT_EQ(raw.integer("PRAGMA user_version"), 2);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE design = 'per-basis' AND case_label = label"), 2);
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

// 2. Refusals -----------------------------------------------------------------------------------

/// Opening `path` throws InputError naming the path with `reason` in its message, and leaves the
/// file, or its absence, exactly as it was (no journal or WAL left behind either).
void expectRefused(const QString& path, RunDatabase::Access access, const QString& reason) {
  SCOPED_TRACE(path.toStdString() + (access == RunDatabase::Access::create ? " (create)" : " (existing)"));
  const std::optional<QByteArray> before = fileBytes(path);
  const bool existed = QFileInfo::exists(path);
  try {
    RunDatabase db(path, access);
    ADD_FAILURE() << "the database was opened";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), path);
    EXPECT_TRUE(QString::fromUtf8(error.what()).startsWith(path + QStringLiteral(": "))) << error.what();
    EXPECT_TRUE(error.reason().contains(reason)) << error.what() << "\nexpected: " << reason.toStdString();
  }
  EXPECT_EQ(fileBytes(path), before);
  EXPECT_EQ(QFileInfo::exists(path), existed);
  for (const char* suffix : {"-journal", "-wal", "-shm"}) EXPECT_FALSE(QFileInfo::exists(path + QLatin1String(suffix))) << suffix;
}

constexpr RunDatabase::Access kBothAccesses[] = {RunDatabase::Access::create, RunDatabase::Access::existing};

TEST_F(RunDatabaseTest, AnotherApplicationsDatabaseIsRefused) {
  {
    RawFile other(file("notes.sqlite"), true);
    other.execute("CREATE TABLE notes (id INTEGER PRIMARY KEY, body TEXT); INSERT INTO notes (body) VALUES ('keep me');");
    RawFile marked(file("marked.sqlite"), true);
    marked.execute("PRAGMA application_id = 42");  // another application's mark, no table yet
  }
  for (const RunDatabase::Access access : kBothAccesses) {
    expectRefused(file("notes.sqlite"), access, QStringLiteral("not a koopinv database (application_id 0x00000000, expected 0x4b4f4f50)"));
    expectRefused(file("marked.sqlite"), access, QStringLiteral("not a koopinv database (application_id 0x0000002a, expected 0x4b4f4f50)"));
  }
}

TEST_F(RunDatabaseTest, ANewerSchemaIsRefused) {
  {
    RawFile newer(file(), true);
    newer.execute("PRAGMA application_id = 1263488848; PRAGMA user_version = 99; CREATE TABLE runs (id INTEGER PRIMARY KEY);");
  }
  ASSERT_EQ(RunDatabase::kApplicationId, 1263488848);
  for (const RunDatabase::Access access : kBothAccesses)
    expectRefused(file(), access, QStringLiteral("schema version 99 is newer than this koopinv's (2): use a newer koopinv"));
}

TEST_F(RunDatabaseTest, AFileThatIsNotSqliteIsRefused) {
  writeFile(file(), "run,seed\n1,7\nThis is a text file, not a database. It is long enough to have a header.\n");
  for (const RunDatabase::Access access : kBothAccesses) expectRefused(file(), access, QStringLiteral("not an SQLite database"));
}

TEST_F(RunDatabaseTest, AnEmptyDatabaseIsRefusedForBrowsing) {
  {
    RawFile empty(file(), true);
    empty.execute("CREATE TABLE t (x); DROP TABLE t; VACUUM;");  // a valid SQLite file without tables
  }
  ASSERT_GT(fileBytes(file())->size(), 0);
  expectRefused(file(), RunDatabase::Access::existing, QStringLiteral("not a koopinv database (it is empty)"));
  writeFile(file("zero.sqlite"), QByteArray());
  expectRefused(file("zero.sqlite"), RunDatabase::Access::existing, QStringLiteral("not a koopinv database (it is empty)"));
}

TEST_F(RunDatabaseTest, AMissingFileIsRefusedForBrowsingAndNotCreated) {
  expectRefused(file("missing.sqlite"), RunDatabase::Access::existing, QStringLiteral("no such database"));
}

TEST_F(RunDatabaseTest, ADirectoryIsRefused) {
  ASSERT_TRUE(QDir(file("")).mkdir(QStringLiteral("folder.sqlite")));
  for (const RunDatabase::Access access : kBothAccesses)
    expectRefused(file("folder.sqlite"), access, QStringLiteral("expected a database file, got a directory or special file"));
  EXPECT_TRUE(QFileInfo(file("folder.sqlite")).isDir());
  EXPECT_TRUE(QDir(file("folder.sqlite")).isEmpty());
}

TEST_F(RunDatabaseTest, ALocationThatCannotBeCreatedIsRefused) {
  // Not even root can create a file in /proc or below a regular file.
  expectRefused(QStringLiteral("/proc/koopinv-test.sqlite"), RunDatabase::Access::create,
                QStringLiteral("cannot open or create the database here"));
  writeFile(file("file.txt"), "a regular file\n");
  expectRefused(file("file.txt") + QStringLiteral("/db.sqlite"), RunDatabase::Access::create,
                QStringLiteral("cannot open or create the database here"));
  EXPECT_EQ(fileBytes(file("file.txt")), QByteArray("a regular file\n"));
}

TEST_F(RunDatabaseTest, ANewFileGetsTheSchemaAndItsMarks) {
  { RunDatabase db(file(), RunDatabase::Access::create); }
  EXPECT_EQ(fileBytes(file())->at(18), 2) << "not in WAL mode";  // file format: write version 2 is WAL
  RawFile raw(file(), true);
  EXPECT_EQ(raw.integer("PRAGMA application_id"), RunDatabase::kApplicationId);
  EXPECT_EQ(raw.integer("PRAGMA user_version"), RunDatabase::kSchemaVersion);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('runs', 'cases', 'metrics', 'series')"), 4);
  const DatabaseCheck check = RunDatabase(file(), RunDatabase::Access::existing).check();
  EXPECT_TRUE(check.ok()) << check.integrity.toStdString();
  EXPECT_EQ(check.schemaVersion, RunDatabase::kSchemaVersion);
  EXPECT_EQ(check.runs, 0);
}

// 3. One run, one transaction ------------------------------------------------------------------

TEST_F(RunDatabaseTest, ARunWhoseStoringFailsMidwayLeavesNoRow) {
  RunDatabase db(file(), RunDatabase::Access::create);
  const StoredRun earlier = handMadeRun(QStringLiteral("earlier"), utc(1000), 1);
  const std::int64_t earlierId = db.storeRun(earlier);
  // Fails the 8th series row of the newest run: case 0 and half of case 1 are in by then.
  RawFile(file(), true).execute(
      "CREATE TRIGGER fail BEFORE INSERT ON series WHEN (SELECT count(*) FROM series s JOIN cases c ON c.id = s.case_id "
      "WHERE c.run_id = (SELECT max(id) FROM runs)) >= 7 BEGIN SELECT RAISE(ABORT, 'injected failure'); END;");
  const TableCounts before = tableCounts(file());
  const StoredRun run = handMadeRun(QStringLiteral("failing"), utc(2000), 3);
  try {
    db.storeRun(run);
    ADD_FAILURE() << "storeRun did not fail";
  } catch (const DatabaseError& error) {
    EXPECT_TRUE(QString::fromUtf8(error.what()).contains(QStringLiteral("injected failure"))) << error.what();
  }
  EXPECT_EQ(tableCounts(file()), before);
  EXPECT_EQ(rowsOfRun(file(), earlierId + 1), (TableCounts{0, 0, 0, 0}));
  EXPECT_EQ(RawFile(file(), true).integer("SELECT count(*) FROM cases WHERE run_id NOT IN (SELECT id FROM runs)"), 0);
  expectSameRun(earlier, db.loadRun(earlierId, true), true);
  EXPECT_EQ(db.listRuns({}).size(), 1u);

  RawFile(file(), true).execute("DROP TRIGGER fail");
  const std::int64_t id = db.storeRun(run);
  expectSameRun(run, db.loadRun(id, true), true);
  EXPECT_EQ(rowsOfRun(file(), id), (TableCounts{1, 3, 15, 15}));
  EXPECT_TRUE(db.check().ok());
}

// 4. Deleting -----------------------------------------------------------------------------------

TEST_F(RunDatabaseTest, DeletingARunRemovesItsRowsFromEveryTable) {
  RunDatabase db(file(), RunDatabase::Access::create);
  const StoredRun run = handMadeRun(QStringLiteral("s"), utc(0), 3);
  const std::int64_t a = db.storeRun(run), b = db.storeRun(run), c = db.storeRun(run);
  ASSERT_EQ(rowsOfRun(file(), b), (TableCounts{1, 3, 15, 15}));
  const std::int64_t firstCaseOfB = RawFile(file(), true).integer("SELECT min(id) FROM cases WHERE run_id = ?1", b);
  db.deleteRuns({b});
  EXPECT_EQ(rowsOfRun(file(), b), (TableCounts{0, 0, 0, 0}));
  // Series and metrics are keyed by case: none may outlive their case.
  RawFile raw(file(), true);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE case_id NOT IN (SELECT id FROM cases)"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics WHERE case_id NOT IN (SELECT id FROM cases)"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE case_id BETWEEN ?1 AND ?1 + 2", firstCaseOfB), 0);
  EXPECT_EQ(tableCounts(file()), (TableCounts{2, 6, 30, 30}));
  expectSameRun(run, db.loadRun(a, true), true);
  expectSameRun(run, db.loadRun(c, true), true);
  EXPECT_THROW(db.loadRun(b, false), InputError);
  EXPECT_TRUE(db.check().ok());
}

TEST_F(RunDatabaseTest, DeletingWithAnUnknownIdDeletesNothing) {
  RunDatabase db(file(), RunDatabase::Access::create);
  const std::int64_t a = db.storeRun(handMadeRun(QStringLiteral("s"), utc(0)));
  const std::int64_t b = db.storeRun(handMadeRun(QStringLiteral("s"), utc(1)));
  const TableCounts before = tableCounts(file());
  try {
    db.deleteRuns({a, 999, b});
    ADD_FAILURE() << "deleteRuns accepted an unknown id";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), QStringLiteral("run 999"));
    EXPECT_EQ(error.reason(), QStringLiteral("no such run in %1; nothing was deleted").arg(file()));
  }
  EXPECT_EQ(tableCounts(file()), before);
  EXPECT_EQ(db.listRuns({}).size(), 2u);
  // The connection is still usable: the failed delete's transaction was rolled back.
  db.deleteRuns({a});
  EXPECT_EQ(db.listRuns({}).size(), 1u);
}

TEST_F(RunDatabaseTest, LoadingAnUnknownRunNamesIt) {
  RunDatabase db(file(), RunDatabase::Access::create);
  try {
    db.loadRun(42, true);
    ADD_FAILURE() << "loadRun found run 42";
  } catch (const InputError& error) {
    EXPECT_EQ(QString::fromUtf8(error.what()), QStringLiteral("run 42: no such run in %1").arg(file()));
  }
}

// 5. Listing ------------------------------------------------------------------------------------

TEST_F(RunDatabaseTest, ListingIsNewestFirstAndFilters) {
  RunDatabase db(file(), RunDatabase::Access::create);
  const QDateTime t0 = utc(1765541594123);
  // Stored out of time order: the listing follows the start time, not the id.
  const std::int64_t middle = db.storeRun(handMadeRun(QStringLiteral("a"), t0.addSecs(60)));
  const std::int64_t oldest = db.storeRun(handMadeRun(QStringLiteral("b"), t0));
  const std::int64_t newest = db.storeRun(handMadeRun(QStringLiteral("a"), t0.addSecs(120)));
  const auto ids = [&](const RunFilter& filter) {
    std::vector<std::int64_t> result;
    for (const RunListing& run : db.listRuns(filter)) result.push_back(run.id);
    return result;
  };
  EXPECT_EQ(ids({}), (std::vector<std::int64_t>{newest, middle, oldest}));
  EXPECT_EQ(ids({QStringLiteral("a"), {}, {}}), (std::vector<std::int64_t>{newest, middle}));
  EXPECT_EQ(ids({QStringLiteral("c"), {}, {}}), std::vector<std::int64_t>{});
  EXPECT_EQ(ids({{}, t0.addSecs(60), {}}), (std::vector<std::int64_t>{newest, middle}));  // since is inclusive
  EXPECT_EQ(ids({{}, t0.addMSecs(60001), {}}), std::vector<std::int64_t>{newest});
  EXPECT_EQ(ids({{}, t0.addSecs(60).toOffsetFromUtc(-5 * 3600), {}}), (std::vector<std::int64_t>{newest, middle}));
  EXPECT_EQ(ids({{}, {}, 2}), (std::vector<std::int64_t>{newest, middle}));
  EXPECT_EQ(ids({QStringLiteral("a"), t0, 1}), std::vector<std::int64_t>{newest});

  const RunListing first = db.listRuns({}).front();
  EXPECT_EQ(first.started, t0.addSecs(120));
  EXPECT_EQ(first.study, QStringLiteral("a"));
  EXPECT_EQ(first.status, QStringLiteral("ok"));
  ASSERT_EQ(first.headline.size(), 2u);
  EXPECT_EQ(first.headline[1].first, QStringLiteral("case 1"));
  EXPECT_EQ(first.headline[1].second, 0.25);  // max_abs_error of case 1
}

// 6. Two connections ----------------------------------------------------------------------------

TEST_F(RunDatabaseTest, TwoConnectionsToOneFileBothStore) {
  RunDatabase first(file(), RunDatabase::Access::create);
  RunDatabase second(file(), RunDatabase::Access::create);
  const StoredRun run = handMadeRun(QStringLiteral("s"), utc(0), 3);
  const std::int64_t a = first.storeRun(run);
  const std::int64_t b = second.storeRun(run);
  EXPECT_NE(a, b);
  expectSameRun(run, first.loadRun(b, true), true);
  expectSameRun(run, second.loadRun(a, true), true);

  // And at the same time, from two threads, one connection each: the busy timeout serialises
  // the transactions.
  constexpr int kEach = 25;
  const auto storeMany = [&](RunDatabase& db, std::string& error) {
    try {
      for (int i = 0; i < kEach; ++i) db.storeRun(run);
    } catch (const std::exception& e) {
      error = e.what();
    }
  };
  std::string errorFirst, errorSecond;
  std::thread other(storeMany, std::ref(second), std::ref(errorSecond));
  storeMany(first, errorFirst);
  other.join();
  EXPECT_EQ(errorFirst, "");
  EXPECT_EQ(errorSecond, "");
  EXPECT_EQ(first.listRuns({}).size(), 2u + 2 * kEach);
  EXPECT_EQ(tableCounts(file()), (TableCounts{2 + 2 * kEach, 3 * (2 + 2 * kEach), 15 * (2 + 2 * kEach), 15 * (2 + 2 * kEach)}));
  EXPECT_TRUE(second.check().ok());
}

}  // namespace
}  // namespace koopinv::app
