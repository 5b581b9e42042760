// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files, its runs: one run is one transaction, deleting removes
// a run's rows from every table and nothing else, loading and deleting unknown runs name them,
// listing is newest first with its filters, two connections to one file both store, the parts
// of a sharded study come back with their positions, and a run is found by its study document,
// seed and code version (run_database_test.h); merging parts: test_shard_merge.cpp.

#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/store/run_database.h"
#include "tests/app/store/run_database_test.h"

namespace koopinv::app::run_database_testing {
namespace {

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
  EXPECT_EQ(rowsOfRun(file(), id), (TableCounts{1, 3, 3 * kMetricsPerEntry, 15}));
  EXPECT_TRUE(db.check().ok());
}

// 4. Deleting -----------------------------------------------------------------------------------

TEST_F(RunDatabaseTest, DeletingARunRemovesItsRowsFromEveryTable) {
  RunDatabase db(file(), RunDatabase::Access::create);
  const StoredRun run = handMadeRun(QStringLiteral("s"), utc(0), 3);
  const std::int64_t a = db.storeRun(run), b = db.storeRun(run), c = db.storeRun(run);
  ASSERT_EQ(rowsOfRun(file(), b), (TableCounts{1, 3, 3 * kMetricsPerEntry, 15}));
  const std::int64_t firstCaseOfB = RawFile(file(), true).integer("SELECT min(id) FROM cases WHERE run_id = ?1", b);
  db.deleteRuns({b});
  EXPECT_EQ(rowsOfRun(file(), b), (TableCounts{0, 0, 0, 0}));
  // Series and metrics are keyed by case: none may outlive their case.
  RawFile raw(file(), true);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE case_id NOT IN (SELECT id FROM cases)"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics WHERE case_id NOT IN (SELECT id FROM cases)"), 0);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE case_id BETWEEN ?1 AND ?1 + 2", firstCaseOfB), 0);
  EXPECT_EQ(tableCounts(file()), (TableCounts{2, 6, 6 * kMetricsPerEntry, 30}));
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
  EXPECT_EQ(tableCounts(file()), (TableCounts{2 + 2 * kEach, 3 * (2 + 2 * kEach), 3 * kMetricsPerEntry * (2 + 2 * kEach), 15 * (2 + 2 * kEach)}));
  EXPECT_TRUE(second.check().ok());
}

// 7. Parts and finding runs ----------------------------------------------------------------------

TEST_F(RunDatabaseTest, APartComesBackWithItsPositionsAndShard) {
  const std::vector<RunPart> parts = handMadeParts(QStringLiteral("s"), utc(1765541594123), 3, 8);
  RunDatabase db(file(), RunDatabase::Access::shard);
  std::vector<std::int64_t> ids;
  for (const RunPart& part : parts) ids.push_back(db.storePart(part));
  EXPECT_EQ(RawFile(file()).integer("SELECT count(*) FROM parts"), 3);
  // The entries are stored at their positions in the complete run.
  EXPECT_EQ(RawFile(file()).integer("SELECT group_concat(position, ',') = '1,4,7' FROM cases WHERE run_id = ?1", ids[1]), 1);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    SCOPED_TRACE(k);
    const RunPart loaded = db.loadPart(ids[k], true);
    expectSameRun(parts[k].run, loaded.run, true);
    EXPECT_EQ(loaded.positions, parts[k].positions);
    EXPECT_EQ(loaded.entryCount, 8);
    EXPECT_EQ(loaded.shardIndex, static_cast<int>(k) + 1);
    EXPECT_EQ(loaded.shardCount, 3);
    EXPECT_EQ(loaded.run.mergedFrom, 0);
  }
  const std::vector<PartListing> listed = db.listParts();
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[2].id, ids[2]);
  EXPECT_EQ(listed[2].study, QStringLiteral("s"));
  EXPECT_EQ(listed[2].documentText, QStringLiteral("{\"name\":\"s\"}"));
  EXPECT_EQ(listed[2].positions, (std::vector<std::int64_t>{2, 5}));
  EXPECT_EQ(listed[2].entryCount, 8);
  EXPECT_EQ(listed[2].shardIndex, 3);
  EXPECT_EQ(listed[2].provenance.host, QStringLiteral("node-3"));
  EXPECT_EQ(listed[2].provenance.codeVersion, QStringLiteral("v1.0"));
  EXPECT_THROW(db.loadPart(999, false), InputError);

  // A shard that computed none of a run's cases stores a part without entries.
  RunPart empty = parts[0];
  empty.run.cases.clear();
  empty.positions.clear();
  const std::int64_t emptyId = db.storePart(empty);
  EXPECT_TRUE(db.loadPart(emptyId, true).run.cases.empty());
  // A part that is not what storedPart makes is a defect of the caller.
  RunPart unordered = parts[0];
  std::swap(unordered.positions[0], unordered.positions[1]);
  EXPECT_THROW(db.storePart(unordered), std::invalid_argument);
  RunPart beyond = parts[0];
  beyond.shardIndex = 4;
  EXPECT_THROW(db.storePart(beyond), std::invalid_argument);

  EXPECT_EQ(db.findPart(parts[1].run.document, 1, QStringLiteral("v1.0"), 2, 3), ids[1]);
  EXPECT_EQ(db.findPart(parts[1].run.document, 1, QStringLiteral("v1.0"), 2, 4), std::nullopt);
  EXPECT_EQ(db.findPart(parts[1].run.document, 2, QStringLiteral("v1.0"), 2, 3), std::nullopt);
  EXPECT_EQ(db.findRun(parts[1].run.document, 1, QStringLiteral("v1.0")), std::nullopt);  // a part is no complete run
}

// koopinv run --resume: the newest complete run of exactly this study document, seed and code
// version.
TEST_F(RunDatabaseTest, ARunIsFoundByItsStudyDocumentSeedAndCodeVersion) {
  RunDatabase db(file(), RunDatabase::Access::create);
  StoredRun run = handMadeRun(QStringLiteral("s"), utc(0));
  run.provenance.codeVersion = QStringLiteral("v1.0");
  run.seed = 7;
  EXPECT_EQ(db.findRun(run.document, 7, QStringLiteral("v1.0")), std::nullopt);
  const std::int64_t first = db.storeRun(run);
  EXPECT_EQ(db.findRun(run.document, 7, QStringLiteral("v1.0")), first);
  const std::int64_t second = db.storeRun(run);
  EXPECT_EQ(db.findRun(run.document, 7, QStringLiteral("v1.0")), second);
  EXPECT_EQ(db.findRun(run.document, 8, QStringLiteral("v1.0")), std::nullopt);
  EXPECT_EQ(db.findRun(run.document, 7, QStringLiteral("v1.1")), std::nullopt);
  QJsonObject other = run.document;
  other[QStringLiteral("seed")] = 7;
  EXPECT_EQ(db.findRun(other, 7, QStringLiteral("v1.0")), std::nullopt);
}

// A merged run keeps the number of its shards.
TEST_F(RunDatabaseTest, TheShardsOfAMergedRunComeBack) {
  RunDatabase db(file(), RunDatabase::Access::create);
  StoredRun run = handMadeRun(QStringLiteral("s"), utc(0));
  run.mergedFrom = 4;
  const std::int64_t id = db.storeRun(run);
  EXPECT_EQ(db.loadRun(id, false).mergedFrom, 4);
  EXPECT_EQ(RawFile(file()).integer("SELECT merged_from FROM runs WHERE id = ?1", id), 4);
  EXPECT_EQ(RawFile(file()).integer("SELECT merged_from IS NULL FROM runs WHERE id = ?1", db.storeRun(handMadeRun(QStringLiteral("s"), utc(0)))), 1);
}

}  // namespace
}  // namespace koopinv::app::run_database_testing
