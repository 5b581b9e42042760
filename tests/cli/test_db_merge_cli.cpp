// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv db merge end to end: a run stored by `koopinv run`, split into two shard files with
// SQLite itself (each keeps the entries of every other case and a parts row, as `koopinv run
// --shard I/2` stores them), merged back byte for byte; `runs show` says it was merged; shard
// files are refused by `runs`, `report` and `run`, checked by `db check`; and the refusals of
// `db merge` exit with 2, leaving OUT as it was (runs_cli.h).

#include <cstdint>
#include <optional>

#include <gtest/gtest.h>

#include <QByteArray>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QTemporaryDir>

#include "tests/cli/runs_cli.h"
#include "tests/support/files.h"
#include "tests/support/raw_sqlite_file.h"

namespace koopinv::testing::runs_cli {
namespace {

class DbMergeCli : public ::testing::Test {
 protected:
  /// whole.sqlite: run 1 of paper-monte-carlo (3 cases, one entry each); shard-I.sqlite: its
  /// entries at positions I-1, I+1, ... as part I/2.
  void SetUp() override {
    const Outcome run = koopinv(words(QStringLiteral("run paper-monte-carlo --db ") + path("whole.sqlite")));
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    for (int index = 1; index <= 2; ++index) {
      ASSERT_TRUE(QFile::copy(path("whole.sqlite"), shard(index)));
      RawFile file(shard(index));
      const std::int64_t entries = file.integer("SELECT count(*) FROM cases");
      ASSERT_EQ(entries, 3);
      file.real("INSERT INTO parts (run_id, shard_index, shard_count, entry_count) VALUES (1, ?1, 2, ?2)", index,
                QString::number(entries));
      file.integer("UPDATE runs SET host = 'node-' || ?1 RETURNING 0", index);
      // Entries of the other shard go, with their metrics and series.
      const char* const drop[] = {"DELETE FROM series WHERE case_id IN (SELECT id FROM cases WHERE position % 2 <> ?1 - 1)",
                                  "DELETE FROM metrics WHERE case_id IN (SELECT id FROM cases WHERE position % 2 <> ?1 - 1)",
                                  "DELETE FROM cases WHERE position % 2 <> ?1 - 1"};
      for (const char* sql : drop) file.integer((std::string(sql) + " RETURNING 0").c_str(), index);
    }
    ASSERT_EQ(RawFile(shard(1)).integer("SELECT count(*) FROM cases"), 2);
    ASSERT_EQ(RawFile(shard(2)).integer("SELECT count(*) FROM cases"), 1);
  }

  QString path(const char* name) const { return dir_.filePath(QString::fromLatin1(name)); }
  QString shard(int index) const { return dir_.filePath(QStringLiteral("shard-%1.sqlite").arg(index)); }
  Places places() const {
    return {{QStringLiteral("out"), path("out.sqlite")}, {QStringLiteral("whole"), path("whole.sqlite")},
            {QStringLiteral("s1"), shard(1)}, {QStringLiteral("s2"), shard(2)}};
  }

 private:
  QTemporaryDir dir_;
};

TEST_F(DbMergeCli, MergesTheShardsBackByteForByte) {
  const Outcome merge = koopinv(words(QStringLiteral("db merge {out} {s1} {s2}"), places()));
  ASSERT_EQ(merge.exitCode, 0) << merge.err.toStdString();
  EXPECT_EQ(merge.out, QByteArray("merged run 1: paper-monte-carlo seed 1 from 2 shards\n"));

  RawFile out(path("out.sqlite"));
  out.real("ATTACH ?2 AS whole", 0, path("whole.sqlite"));
  const char* const sameRows[] = {
      "SELECT position, label, overrides, method, status, experiments, rank, threshold, residual, K, singular_values, "
      "diverged_at, case_label, reference, design, lambda FROM %1cases",
      "SELECT c.position, m.name, m.value FROM %1metrics m JOIN %1cases c ON c.id = m.case_id",
      "SELECT c.position, s.name, s.count, s.data FROM %1series s JOIN %1cases c ON c.id = s.case_id",
      "SELECT study, study_document, source, seed, status, code_version, code_dirty, measurement FROM %1runs"};
  for (const char* rows : sameRows) {
    SCOPED_TRACE(rows);
    const std::string mine = QString::fromLatin1(rows).arg(QString()).toStdString();
    const std::string theirs = QString::fromLatin1(rows).arg(QStringLiteral("whole.")).toStdString();
    EXPECT_GT(out.integer(("SELECT count(*) FROM (" + mine + ")").c_str()), 0);
    EXPECT_EQ(out.integer(("SELECT count(*) FROM (" + mine + ")").c_str()), out.integer(("SELECT count(*) FROM (" + theirs + ")").c_str()));
    EXPECT_EQ(out.integer(("SELECT count(*) FROM (" + mine + " EXCEPT " + theirs + ")").c_str()), 0);
  }
  EXPECT_EQ(out.integer("SELECT count(*) FROM runs WHERE merged_from = 2 AND host = 'node-1, node-2' AND command LIKE 'koopinv db merge %'"), 1);

  // runs show says so; a run computed in one process has no merged_from.
  const Outcome show = koopinv(words(QStringLiteral("runs show 1 --db {out}"), places()));
  EXPECT_EQ(show.exitCode, 0) << show.err.toStdString();
  EXPECT_TRUE(show.out.contains("\n  merged from 2 shards\n")) << show.out.toStdString();
  const Outcome json = koopinv(words(QStringLiteral("runs show 1 --json --db {out}"), places()));
  EXPECT_EQ(parseObject(json.out)[QStringLiteral("run")][QStringLiteral("merged_from")].toInt(), 2);
  const Outcome whole = koopinv(words(QStringLiteral("runs show 1 --json --db {whole}"), places()));
  EXPECT_TRUE(parseObject(whole.out)[QStringLiteral("run")][QStringLiteral("merged_from")].isNull());
  EXPECT_FALSE(koopinv(words(QStringLiteral("runs show 1 --db {whole}"), places())).out.contains("merged from"));
  // The merged run is a run like any other: listed, and its report drawn.
  const Outcome list = koopinv(words(QStringLiteral("runs list --json --db {out}"), places()));
  EXPECT_EQ(runIds(parseObject(list.out)[QStringLiteral("runs")].toArray()), std::vector<std::int64_t>{1});
}

TEST_F(DbMergeCli, JsonNamesTheMergedRuns) {
  const Outcome merge = koopinv(words(QStringLiteral("db merge {out} {s2} {s1} --json"), places()));
  ASSERT_EQ(merge.exitCode, 0) << merge.err.toStdString();
  const QJsonObject result = parseObject(merge.out);
  EXPECT_EQ(result[QStringLiteral("path")].toString(), path("out.sqlite"));
  const QJsonArray runs = result[QStringLiteral("runs")].toArray();
  ASSERT_EQ(runs.size(), 1);
  EXPECT_EQ(runs[0][QStringLiteral("run_id")].toInt(), 1);
  EXPECT_EQ(runs[0][QStringLiteral("study")].toString(), QStringLiteral("paper-monte-carlo"));
  EXPECT_EQ(runs[0][QStringLiteral("seed")].toInt(), 1);
  EXPECT_EQ(runs[0][QStringLiteral("merged_from")].toInt(), 2);
}

TEST_F(DbMergeCli, AShardFileIsCheckedButNotBrowsed) {
  const Outcome check = koopinv(words(QStringLiteral("db check --db {s1}"), places()));
  EXPECT_EQ(check.exitCode, 0) << check.err.toStdString();
  EXPECT_EQ(QString::fromUtf8(check.out),
            QStringLiteral("%1: integrity ok, schema version 4, shard file: 1 part(s), 2 case(s); assemble with koopinv db merge "
                           "OUT.sqlite SHARD...\n")
                .arg(shard(1)));
  const QJsonObject json = parseObject(koopinv(words(QStringLiteral("db check --json --db {s1}"), places())).out);
  EXPECT_EQ(json[QStringLiteral("kind")].toString(), QStringLiteral("shard"));
  EXPECT_EQ(json[QStringLiteral("parts")].toInt(), 1);
  EXPECT_EQ(json[QStringLiteral("runs")].toInt(), 0);
  EXPECT_EQ(parseObject(koopinv(words(QStringLiteral("db check --json --db {whole}"), places())).out)[QStringLiteral("kind")].toString(),
            QStringLiteral("runs"));

  const QString refusal = QStringLiteral(
      "koopinv: error: %1: holds the parts of a sharded study (koopinv run --shard); assemble them with "
      "'koopinv db merge OUT.sqlite SHARD...' first\n")
                              .arg(shard(1));
  const std::optional<QByteArray> before = fileBytes(shard(1));
  for (const char* command : {"runs list --db {s1}", "runs show 1 --db {s1}", "report 1 --db {s1}", "run paper-nominal --db {s1}"}) {
    SCOPED_TRACE(command);
    const Outcome outcome = koopinv(words(QString::fromLatin1(command), places()));
    EXPECT_EQ(outcome.exitCode, 2);
    EXPECT_TRUE(QString::fromUtf8(outcome.err).endsWith(refusal)) << outcome.err.toStdString();
  }
  EXPECT_EQ(fileBytes(shard(1)), before);
}

// Each refusal: exit 2, its message, and OUT as it was (not created when it did not exist).
TEST_F(DbMergeCli, RefusalsExitWith2AndLeaveOutAsItWas) {
  struct Refusal {
    const char* arguments;
    const char* message;
  };
  const Refusal refusals[] = {
      {"db merge {out} {s1}",
       "koopinv: error: paper-monte-carlo seed 1: position 1 of its 3 entries is missing (no part of shard 2/2 among the 1 "
       "input(s)); merge the files of all 2 shards\n"},
      {"db merge {out} {s1} {s2} {s1}", "koopinv: error: {s1}: is given twice (also as {s1}); each shard file is merged once\n"},
      {"db merge {out} {s1} {whole}",
       "koopinv: error: {whole}: holds complete runs, not the parts of a sharded study: koopinv db merge assembles the shard "
       "files of koopinv run --shard\n"},
      {"db merge {out}", "koopinv: error: db merge: expected OUT.sqlite and one or more shard files, got 1 argument(s)\n"},
      {"db merge {s1} {s1} {s2}", "koopinv: error: {s1}: is also the output"},
  };
  for (const bool existing : {false, true}) {
    if (existing) {
      ASSERT_EQ(koopinv(words(QStringLiteral("db merge {out} {s1} {s2}"), places())).exitCode, 0);
    }
    const std::optional<QByteArray> before = fileBytes(path("out.sqlite"));
    ASSERT_EQ(before.has_value(), existing);
    for (const Refusal& refusal : refusals) {
      SCOPED_TRACE(refusal.arguments);
      const Outcome outcome = koopinv(words(QString::fromLatin1(refusal.arguments), places()));
      EXPECT_EQ(outcome.exitCode, 2);
      const QString message = fill(QString::fromLatin1(refusal.message), places());
      EXPECT_TRUE(QString::fromUtf8(outcome.err).startsWith(message)) << outcome.err.toStdString() << "expected: " << message.toStdString();
      EXPECT_TRUE(outcome.out.isEmpty()) << outcome.out.toStdString();
      EXPECT_EQ(fileBytes(path("out.sqlite")), before);
    }
  }
  // Merging the same shards again: OUT already holds the run.
  const Outcome again = koopinv(words(QStringLiteral("db merge {out} {s1} {s2}"), places()));
  EXPECT_EQ(again.exitCode, 2);
  EXPECT_TRUE(again.err.contains("already holds run 1, paper-monte-carlo seed 1 of the same study document and code version; "
                                 "nothing was merged"))
      << again.err.toStdString();
  EXPECT_EQ(RawFile(path("out.sqlite")).integer("SELECT count(*) FROM runs"), 1);
}

TEST_F(DbMergeCli, HelpDescribesMerge) {
  for (const char* arguments : {"db --help", "db merge --help", "db check --help"}) {
    SCOPED_TRACE(arguments);
    const Outcome help = koopinv(words(QString::fromLatin1(arguments)));
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_TRUE(help.out.contains("koopinv db merge OUT.sqlite SHARD.sqlite... [--json]")) << help.out.toStdString();
  }
  const Outcome bare = koopinv({QStringLiteral("db")});
  EXPECT_EQ(bare.exitCode, 2);
  const Outcome unknown = koopinv(words(QStringLiteral("db join a b")));
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(unknown.err.contains("db: expected 'check' or 'merge', got 'join'")) << unknown.err.toStdString();
}

}  // namespace
}  // namespace koopinv::testing::runs_cli
