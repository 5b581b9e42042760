// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files, its runs: one run is one transaction, deleting removes
// a run's rows from every table and nothing else, loading and deleting unknown runs name them,
// listing is newest first with its filters, and two connections to one file both store
// (run_database_test.h).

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
}  // namespace koopinv::app::run_database_testing
