// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The run database on real SQLite files, as its tests drive it: the RunDatabaseTest fixture (a
/// temporary directory of each test), runs computed with runCase as `koopinv run` computes them
/// or made by hand, the parts of a hand-made run split over shards, the tables of schema version
/// 2, the rows of each table counted through a connection of the test's own
/// (raw_sqlite_file.h), and a stored run compared field by field, doubles to the bit.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tests/support/raw_sqlite_file.h"

#include <QDateTime>
#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QTemporaryDir>

#include "app/store/run_database.h"
#include "app/study/study_file.h"

namespace koopinv::app::run_database_testing {

using koopinv::testing::fileBytes;
using koopinv::testing::writeFile;

using testing::RawFile;

/// The rows of every table, for "nothing else changed".
/// The rows of the metrics table per entry: one per metric of core/tracking.h (kTrackingMetrics).
inline constexpr std::int64_t kMetricsPerEntry = static_cast<std::int64_t>(kTrackingMetrics.size());

struct TableCounts {
  std::int64_t runs, cases, metrics, series;
  bool operator==(const TableCounts&) const = default;
};

inline TableCounts tableCounts(const QString& path) {
  RawFile file(path, true);
  return {file.integer("SELECT count(*) FROM runs"), file.integer("SELECT count(*) FROM cases"),
          file.integer("SELECT count(*) FROM metrics"), file.integer("SELECT count(*) FROM series")};
}

/// The rows that belong to run `id` in each table.
inline TableCounts rowsOfRun(const QString& path, std::int64_t id) {
  RawFile file(path, true);
  return {file.integer("SELECT count(*) FROM runs WHERE id = ?1", id),
          file.integer("SELECT count(*) FROM cases WHERE run_id = ?1", id),
          file.integer("SELECT count(*) FROM metrics WHERE run_id = ?1", id),
          file.integer("SELECT count(*) FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = ?1", id)};
}

template <typename Derived>
inline bool sameBits(const Eigen::DenseBase<Derived>& a, const Eigen::DenseBase<Derived>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.derived().data(), b.derived().data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

inline bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline QDateTime utc(std::int64_t msecsSinceEpoch) { return QDateTime::fromMSecsSinceEpoch(msecsSinceEpoch, Qt::UTC); }

/// A run of a built-in study, its cases computed with runCase as `koopinv run` computes them.
inline StoredRun computedRun(const QString& name, std::uint64_t seed) {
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
inline StoredRun handMadeRun(const QString& study, const QDateTime& started, int cases = 2) {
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

/// The parts of handMadeRun(study, started, entries) split round-robin over `shards` shards, as
/// koopinv run --shard I/N stores them: shard I holds the entries I-1, I-1+N, ... Shard I ran
/// on host "node-I" with I threads, I seconds after `started`, for 0.25 I seconds of compute;
/// every part has code version "v1.0".
inline std::vector<RunPart> handMadeParts(const QString& study, const QDateTime& started, int shards, int entries = 8) {
  const StoredRun whole = handMadeRun(study, started, entries);
  std::vector<RunPart> parts;
  for (int index = 1; index <= shards; ++index) {
    RunPart part;
    part.run = whole;
    part.run.cases.clear();
    for (int i = index - 1; i < entries; i += shards) {
      part.run.cases.push_back(whole.cases[static_cast<std::size_t>(i)]);
      part.positions.push_back(i);
    }
    part.entryCount = entries;
    part.shardIndex = index;
    part.shardCount = shards;
    RunProvenance& p = part.run.provenance;
    p.codeVersion = QStringLiteral("v1.0");
    p.host = QStringLiteral("node-%1").arg(index);
    p.threads = index;
    p.started = started.addSecs(index);
    p.finished = p.started.addMSecs(250);
    p.computeSeconds = 0.25 * index;
    parts.push_back(std::move(part));
  }
  return parts;
}

/// Stores `parts` in the shard file `path` (created when missing).
inline void storeParts(const QString& path, const std::vector<RunPart>& parts) {
  RunDatabase db(path, RunDatabase::Access::shard);
  for (const RunPart& part : parts) db.storePart(part);
}

/// The tables of schema version 2, as koopinv wrote them before the parts of sharded studies.
inline constexpr const char* kVersion2Schema = R"sql(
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
  measurement     TEXT                -- koopinv identify: the plan's manifest and the measured files' hashes (JSON); NULL when simulated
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
  name            TEXT    NOT NULL,   -- t | y_d | u | y | y_clean | ridge.lambda | ridge.criterion | ridge.residual | ridge.norm
  count           INTEGER NOT NULL,
  data            BLOB    NOT NULL,   -- count little-endian IEEE 754 float64
  PRIMARY KEY (case_id, name)
);
)sql";

/// Every stored field of `b` equals `a`'s, doubles to the bit; series too when `withSeries`.
inline void expectSameRun(const StoredRun& a, const StoredRun& b, bool withSeries) {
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

}  // namespace koopinv::app::run_database_testing
