// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv db merge on real SQLite files: runs computed as `koopinv run` computes them, split over
// shard files by storedPart and merged, are byte-identical to the same runs stored by one
// process; the provenance is combined; shards without entries are fine; and every refusal
// (a missing part, a part twice, another split, study document, code version or shard count,
// a database of complete runs as input, a run OUT already holds) names its file and field and
// leaves OUT as it was, as does a failure while storing (run_database_test.h).

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>

#include "app/run/run_executor.h"
#include "app/store/run_database.h"
#include "app/store/shard_merge.h"
#include "tests/app/store/run_database_test.h"

namespace koopinv::app::run_database_testing {
namespace {

const QString kMerge = QStringLiteral("koopinv db merge out.sqlite shard-1.sqlite ...");

/// The part of `run` that shard `index` of `count` computes: the cases c with c % count =
/// index - 1, whole (all their test references). Shard I started I seconds after the run and
/// took 0.25 I seconds of compute.
RunResult shardOf(const RunResult& run, int index, int count) {
  RunResult part;
  part.study = run.study;
  part.seed = run.seed;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    if (static_cast<int>(run.caseOf[i] % static_cast<std::size_t>(count)) != index - 1) continue;
    part.cases.push_back(run.cases[i]);
    part.caseOf.push_back(run.caseOf[i]);
    part.referenceOf.push_back(run.referenceOf[i]);
  }
  part.started = run.started + std::chrono::seconds(index);
  part.finished = run.finished + std::chrono::seconds(index);
  part.computeSeconds = 0.25 * index;
  return part;
}

/// The rows of the entries of every run, keyed by (study, seed, position), without the ids: the
/// same in `a` and in the attached database `b`, texts and blobs byte for byte.
constexpr const char* kCaseRows =
    "SELECT r.study, r.seed, c.position, c.label, c.overrides, c.method, c.status, c.experiments, c.rank, c.threshold, "
    "c.residual, c.K, c.singular_values, c.diverged_at, c.case_label, c.reference, c.design, c.lambda, typeof(c.threshold), "
    "typeof(c.residual), typeof(c.lambda) FROM %1cases c JOIN %1runs r ON r.id = c.run_id";
constexpr const char* kMetricRows =
    "SELECT r.study, r.seed, c.position, m.name, m.value, typeof(m.value) FROM %1metrics m JOIN %1cases c ON c.id = m.case_id "
    "JOIN %1runs r ON r.id = m.run_id";
constexpr const char* kSeriesRows =
    "SELECT r.study, r.seed, c.position, s.name, s.count, s.data FROM %1series s JOIN %1cases c ON c.id = s.case_id "
    "JOIN %1runs r ON r.id = c.run_id";

/// The number of rows of `rows` (with %1 the schema prefix) in one database and not the other.
std::int64_t rowsNotInBoth(RawFile& file, const char* rows) {
  const std::string main = QString::fromLatin1(rows).arg(QString()).toStdString();
  const std::string other = QString::fromLatin1(rows).arg(QStringLiteral("a.")).toStdString();
  return file.integer(("SELECT (SELECT count(*) FROM (" + main + " EXCEPT " + other + ")) + (SELECT count(*) FROM (" + other +
                       " EXCEPT " + main + "))")
                          .c_str());
}

/// mergeShards refuses: an InputError naming `path`, with `reason` in its message; OUT is left
/// exactly as it was (not created when it did not exist).
void expectMergeRefused(const QString& out, const QStringList& inputs, const QString& path, const QString& reason) {
  const std::optional<QByteArray> before = fileBytes(out);
  try {
    mergeShards(out, inputs, kMerge);
    ADD_FAILURE() << "the shards were merged";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), path) << error.what();
    EXPECT_TRUE(error.reason().contains(reason)) << error.what() << "\nexpected: " << reason.toStdString();
  }
  EXPECT_EQ(fileBytes(out), before);
  EXPECT_EQ(QFileInfo::exists(out), before.has_value());
}

// 1. What a merge stores --------------------------------------------------------------------------

// Two runs (a study of test references, ridge fits and baselines, and a sweep that keeps only some
// series) computed on 2 threads, stored whole in A, and split case by case over 4 shard files and
// merged into B: B's rows of cases, metrics and series and its study documents are A's, byte for
// byte, and read back to the bit.
TEST_F(RunDatabaseTest, AMergedRunIsByteIdenticalToTheRunStoredByOneProcess) {
  const LoadedStudy generalization = loadStudy(QStringLiteral("generalization"));
  const LoadedStudy sweep = loadStudy(QStringLiteral("paper-sweep"));
  const std::vector<RunResult> runs = executeRuns({{&generalization, 1, true, {}}, {&sweep, 2, true, {}}}, 2);
  RunProvenance environment = currentProvenance();
  environment.threads = 2;
  environment.command = QStringLiteral("koopinv run generalization paper-sweep");
  {
    RunDatabase a(file("a.sqlite"), RunDatabase::Access::create);
    for (const RunResult& run : runs) a.storeRun(storedRun(run, environment));
  }
  QStringList shards;
  for (int index = 1; index <= 4; ++index) {
    shards << file(("shard-" + std::to_string(index) + ".sqlite").c_str());
    RunProvenance shardEnvironment = environment;
    shardEnvironment.host = QStringLiteral("node-%1").arg(index);
    shardEnvironment.threads = index;
    RunDatabase shard(shards.back(), RunDatabase::Access::shard);
    for (const RunResult& run : runs) shard.storePart(storedPart(shardOf(run, index, 4), shardEnvironment, index, 4));
  }

  const std::vector<MergedRun> merged = mergeShards(file("b.sqlite"), shards, kMerge);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].study, QStringLiteral("generalization"));
  EXPECT_EQ(merged[0].seed, 1u);
  EXPECT_EQ(merged[1].study, QStringLiteral("paper-sweep"));
  EXPECT_EQ(merged[1].seed, 2u);
  EXPECT_EQ(merged[1].shards, 4);

  RawFile b(file("b.sqlite"));
  b.real("ATTACH ?2 AS a", 0, file("a.sqlite"));
  ASSERT_EQ(b.integer("SELECT count(*) FROM cases"), 27 + static_cast<std::int64_t>(runs[1].cases.size()));
  EXPECT_EQ(b.integer("SELECT count(*) FROM cases"), b.integer("SELECT count(*) FROM a.cases"));
  EXPECT_EQ(b.integer("SELECT count(*) FROM metrics"), b.integer("SELECT count(*) FROM a.metrics"));
  EXPECT_EQ(b.integer("SELECT count(*) FROM series"), b.integer("SELECT count(*) FROM a.series"));
  // store_series kept the series of some points of the sweep only.
  EXPECT_LT(b.integer("SELECT count(*) FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = 2"),
            5 * static_cast<std::int64_t>(runs[1].cases.size()));
  EXPECT_EQ(rowsNotInBoth(b, kCaseRows), 0);
  EXPECT_EQ(rowsNotInBoth(b, kMetricRows), 0);
  EXPECT_EQ(rowsNotInBoth(b, kSeriesRows), 0);
  EXPECT_EQ(b.integer("SELECT count(*) FROM runs r JOIN a.runs q ON q.study = r.study AND q.seed = r.seed "
                      "WHERE r.study_document = q.study_document AND r.source = q.source AND r.status = q.status "
                      "AND r.code_version = q.code_version AND r.code_dirty = q.code_dirty AND r.measurement IS q.measurement "
                      "AND r.merged_from = 4 AND q.merged_from IS NULL"),
            2);
  // Each shard file held its cases' entries at their positions in the complete run.
  for (const QString& shard : shards) {
    RawFile part(shard);
    part.real("ATTACH ?2 AS a", 0, file("a.sqlite"));
    EXPECT_EQ(part.integer("SELECT count(*) FROM cases c JOIN runs r ON r.id = c.run_id JOIN a.runs q ON q.study = r.study "
                           "JOIN a.cases d ON d.run_id = q.id AND d.label = c.label AND d.position = c.position"),
              part.integer("SELECT count(*) FROM cases"));
  }

  // And read back: every entry to the bit; the provenance combined from the parts.
  RunDatabase a(file("a.sqlite"), RunDatabase::Access::existing), database(file("b.sqlite"), RunDatabase::Access::existing);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    SCOPED_TRACE(runs[r].study->study.name);
    StoredRun whole = a.loadRun(static_cast<std::int64_t>(r) + 1, true);
    const StoredRun assembled = database.loadRun(merged[r].id, true);
    EXPECT_EQ(assembled.mergedFrom, 4);
    const RunProvenance& p = assembled.provenance;
    EXPECT_EQ(p.started, utcTime(runs[r].started + std::chrono::seconds(1)));
    EXPECT_EQ(p.finished, utcTime(runs[r].finished + std::chrono::seconds(4)));
    EXPECT_EQ(p.wallSeconds, static_cast<double>(p.started.msecsTo(p.finished)) / 1000.0);
    EXPECT_EQ(p.computeSeconds, 0.25 + 0.5 + 0.75 + 1.0);
    EXPECT_EQ(p.threads, 4);
    EXPECT_EQ(p.host, QStringLiteral("node-1, node-2, node-3, node-4"));
    EXPECT_EQ(p.command, kMerge);
    EXPECT_EQ(p.codeVersion, environment.codeVersion);
    EXPECT_EQ(p.eigenVersion, environment.eigenVersion);
    whole.provenance = p;
    expectSameRun(whole, assembled, true);
  }
  EXPECT_TRUE(database.check().ok());
}

// A shard that computed none of a run's cases stored a part without entries (its times are those
// of no computation and are not counted), or no part at all: the run is complete either way.
TEST_F(RunDatabaseTest, ShardsWithoutEntriesAreMerged) {
  const QDateTime t0 = utc(1765541594123);
  std::vector<RunPart> parts = handMadeParts(QStringLiteral("s"), t0, 4, 3);
  ASSERT_TRUE(parts[3].positions.empty());
  parts[3].run.provenance.started = utc(0);
  parts[3].run.provenance.finished = utc(0);
  for (int index = 1; index <= 4; ++index) storeParts(file(("shard-" + std::to_string(index) + ".sqlite").c_str()), {parts[index - 1]});
  const QStringList all{file("shard-1.sqlite"), file("shard-2.sqlite"), file("shard-3.sqlite"), file("shard-4.sqlite")};
  const std::vector<MergedRun> merged = mergeShards(file("out.sqlite"), all, kMerge);
  ASSERT_EQ(merged.size(), 1u);
  const StoredRun run = RunDatabase(file("out.sqlite"), RunDatabase::Access::existing).loadRun(merged[0].id, true);
  EXPECT_EQ(run.provenance.started, t0.addSecs(1));
  EXPECT_EQ(run.provenance.finished, t0.addSecs(3).addMSecs(250));
  EXPECT_EQ(run.provenance.wallSeconds, 2.25);
  EXPECT_EQ(run.provenance.host, QStringLiteral("node-1, node-2, node-3, node-4"));
  StoredRun whole = handMadeRun(QStringLiteral("s"), t0, 3);
  whole.provenance = run.provenance;
  expectSameRun(whole, run, true);

  // Without shard 4's file: the same entries.
  const std::vector<MergedRun> again = mergeShards(file("out-3.sqlite"), all.mid(0, 3), kMerge);
  const StoredRun without = RunDatabase(file("out-3.sqlite"), RunDatabase::Access::existing).loadRun(again[0].id, true);
  EXPECT_EQ(without.provenance.host, QStringLiteral("node-1, node-2, node-3"));
  EXPECT_EQ(without.mergedFrom, 4);
  whole.provenance = without.provenance;
  expectSameRun(whole, without, true);
}

// Several runs in each shard file, the parts of one shard in several files, and OUT a database
// that already holds runs: each run is assembled from its own parts, in the order they appear.
TEST_F(RunDatabaseTest, RunsAreAssembledFromTheirOwnPartsInTheOrderTheyAppear) {
  std::vector<RunPart> one = handMadeParts(QStringLiteral("s"), utc(0), 2), two = handMadeParts(QStringLiteral("s"), utc(0), 2);
  for (RunPart& part : two) part.run.seed = 2;
  const std::vector<RunPart> other = handMadeParts(QStringLiteral("t"), utc(0), 2, 3);
  storeParts(file("shard-1.sqlite"), {two[0], one[0], other[0]});
  storeParts(file("shard-2.sqlite"), {one[1], two[1]});
  storeParts(file("shard-2b.sqlite"), {other[1]});
  const StoredRun existing = handMadeRun(QStringLiteral("earlier"), utc(0));
  RunDatabase(file("out.sqlite"), RunDatabase::Access::create).storeRun(existing);
  const std::vector<MergedRun> merged =
      mergeShards(file("out.sqlite"), {file("shard-1.sqlite"), file("shard-2.sqlite"), file("shard-2b.sqlite")}, kMerge);
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].seed, 2u);
  EXPECT_EQ(merged[1].seed, 1u);
  EXPECT_EQ(merged[2].study, QStringLiteral("t"));
  EXPECT_EQ(merged[0].id, 2);
  RunDatabase out(file("out.sqlite"), RunDatabase::Access::existing);
  expectSameRun(existing, out.loadRun(1, true), true);
  for (std::size_t k = 0; k < merged.size(); ++k) {
    const StoredRun run = out.loadRun(merged[k].id, true);
    StoredRun whole = handMadeRun(merged[k].study, utc(0), merged[k].study == QStringLiteral("t") ? 3 : 8);
    whole.seed = merged[k].seed;
    whole.provenance = run.provenance;
    expectSameRun(whole, run, true);
    EXPECT_EQ(run.mergedFrom, 2);
  }
}

// 2. Refusals -------------------------------------------------------------------------------------

class ShardMergeRefusal : public RunDatabaseTest {
 protected:
  /// Shard files shard-I.sqlite of a run of 8 entries over 4 shards, OUT a database of one run.
  void SetUp() override {
    parts_ = handMadeParts(QStringLiteral("s"), utc(0), 4);
    for (int index = 1; index <= 4; ++index) storeParts(shard(index), {parts_[static_cast<std::size_t>(index) - 1]});
    RunDatabase(out(), RunDatabase::Access::create).storeRun(handMadeRun(QStringLiteral("earlier"), utc(0)));
  }
  QString shard(int index) const { return file(("shard-" + std::to_string(index) + ".sqlite").c_str()); }
  QString out() const { return file("out.sqlite"); }
  QStringList shards() const { return {shard(1), shard(2), shard(3), shard(4)}; }

  std::vector<RunPart> parts_;
};

TEST_F(ShardMergeRefusal, AMissingPartIsRefusedNamingTheShardAndPositions) {
  expectMergeRefused(out(), {shard(1), shard(2), shard(4)}, QStringLiteral("s seed 1"),
                     QStringLiteral("positions 2, 6 of its 8 entries are missing (no part of shard 3/4 among the 3 input(s)); "
                                    "merge the files of all 4 shards"));
  expectMergeRefused(file("new.sqlite"), {shard(2)}, QStringLiteral("s seed 1"),
                     QStringLiteral("positions 0, 2-4, 6-7 of its 8 entries are missing (no part of shard 1/4, 3/4, 4/4"));
}

TEST_F(ShardMergeRefusal, APartInTwoInputsIsRefusedNamingBoth) {
  ASSERT_TRUE(QFile::copy(shard(2), file("copy.sqlite")));
  expectMergeRefused(out(), shards() << file("copy.sqlite"), file("copy.sqlite"),
                     QStringLiteral("shard 2/4 of s seed 1 (positions 1, 5) is in both %1 and %2; each shard's part is merged once")
                         .arg(shard(2), file("copy.sqlite")));
  storeParts(shard(3), {parts_[2]});  // the same part twice in one file
  expectMergeRefused(out(), shards(), shard(3),
                     QStringLiteral("shard 3/4 of s seed 1 (positions 2, 6) is in %1 twice (parts 1 and 2)").arg(shard(3)));
  expectMergeRefused(out(), {shard(1), shard(2), shard(1)}, shard(1),
                     QStringLiteral("is given twice (also as %1); each shard file is merged once").arg(shard(1)));
  expectMergeRefused(shard(1), shards(), shard(1), QStringLiteral("is also the output"));
}

TEST_F(ShardMergeRefusal, PartsOfAnotherSplitAreRefused) {
  std::vector<RunPart> halves = handMadeParts(QStringLiteral("s"), utc(0), 2);
  halves[0].positions = {0, 1, 2, 3};
  halves[1].positions = {3, 4, 5, 6, 7};
  halves[1].run.cases.push_back(halves[1].run.cases.back());
  halves[1].run.cases.back().result.label = "case 8";
  storeParts(file("half-1.sqlite"), {halves[0]});
  storeParts(file("half-2.sqlite"), {halves[1]});
  expectMergeRefused(out(), {file("half-1.sqlite"), file("half-2.sqlite")}, file("half-2.sqlite"),
                     QStringLiteral("position 3 of s seed 1 (shard 2/2) is also in %1 (shard 1/2); the shards were split differently")
                         .arg(file("half-1.sqlite")));
  expectMergeRefused(out(), {shard(1), shard(2), file("half-2.sqlite")}, file("half-2.sqlite"),
                     QStringLiteral("shard_count 2 of s seed 1 differs from 4 in %1; the shards of a run are one split of it").arg(shard(1)));
}

TEST_F(ShardMergeRefusal, AnotherCodeVersionIsRefused) {
  RunPart part = parts_[2];
  part.run.provenance.codeVersion = QStringLiteral("v1.1");
  storeParts(file("other.sqlite"), {part});
  expectMergeRefused(out(), {shard(1), shard(2), file("other.sqlite"), shard(4)}, file("other.sqlite"),
                     QStringLiteral("code_version 'v1.1' of s seed 1 differs from 'v1.0' in %1; the shards of a run are computed by one build")
                         .arg(shard(1)));
}

TEST_F(ShardMergeRefusal, AnotherStudyDocumentIsRefusedNamingTheField) {
  RunPart part = parts_[1];
  part.run.document[QStringLiteral("tracking")] = QJsonObject{{QStringLiteral("horizon"), 40}};
  storeParts(file("other.sqlite"), {part});
  expectMergeRefused(out(), {shard(1), file("other.sqlite"), shard(3), shard(4)}, file("other.sqlite"),
                     QStringLiteral("study_document of s seed 1 differs at tracking.horizon: 40 here, (absent) in %1; "
                                    "the shards of a run are computed from one study document")
                         .arg(shard(1)));
}

TEST_F(ShardMergeRefusal, ADatabaseOfCompleteRunsIsNoInput) {
  expectMergeRefused(file("new.sqlite"), {shard(1), out()}, out(),
                     QStringLiteral("holds complete runs, not the parts of a sharded study: koopinv db merge assembles the shard files"));
  expectMergeRefused(out(), {shard(1), file("missing.sqlite")}, file("missing.sqlite"), QStringLiteral("no such database"));
  EXPECT_FALSE(QFileInfo::exists(file("missing.sqlite")));
  // Nor is a shard file an output.
  ASSERT_TRUE(QFile::copy(shard(4), file("copy.sqlite")));
  expectMergeRefused(shard(4), {shard(1), shard(2), shard(3), file("copy.sqlite")}, shard(4),
                     QStringLiteral("holds the parts of a sharded study (koopinv run --shard); assemble them with"));
}

// Merging the same shards twice into one OUT: the second merge stores nothing, not even the runs
// OUT does not hold yet.
TEST_F(ShardMergeRefusal, ARunOutAlreadyHoldsIsRefusedAndNothingIsMerged) {
  ASSERT_EQ(mergeShards(out(), shards(), kMerge).size(), 1u);
  std::vector<RunPart> other = handMadeParts(QStringLiteral("s"), utc(0), 4);
  for (RunPart& part : other) part.run.seed = 0;  // first in the inputs: stored, then rolled back
  for (int index = 1; index <= 4; ++index) storeParts(file(("other-" + std::to_string(index) + ".sqlite").c_str()), {other[index - 1]});
  const TableCounts before = tableCounts(out());
  expectMergeRefused(out(), QStringList{file("other-1.sqlite"), file("other-2.sqlite"), file("other-3.sqlite"), file("other-4.sqlite")} + shards(),
                     out(), QStringLiteral("already holds run 2, s seed 1 of the same study document and code version; nothing was merged"));
  EXPECT_EQ(tableCounts(out()), before);
}

// A failure while storing (here a trigger failing the second run) leaves OUT as it was: all runs
// are one transaction.
TEST_F(ShardMergeRefusal, AFailureWhileStoringLeavesOutAsItWas) {
  std::vector<RunPart> other = handMadeParts(QStringLiteral("t"), utc(0), 1);
  storeParts(shard(1), other);
  RawFile(out(), true).execute(
      "CREATE TRIGGER fail BEFORE INSERT ON runs WHEN NEW.study = 't' BEGIN SELECT RAISE(ABORT, 'injected failure'); END;");
  const TableCounts before = tableCounts(out());
  EXPECT_THROW(mergeShards(out(), shards(), kMerge), DatabaseError);
  EXPECT_EQ(tableCounts(out()), before);
  RawFile(out(), true).execute("DROP TRIGGER fail");
  EXPECT_EQ(mergeShards(out(), shards(), kMerge).size(), 2u);
  EXPECT_EQ(tableCounts(out()), (TableCounts{3, 2 + 8 + 8, kMetricsPerEntry * 18, 5 * 18}));
}

}  // namespace
}  // namespace koopinv::app::run_database_testing
