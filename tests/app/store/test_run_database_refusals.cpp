// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files, the refusals: another application's database, a newer
// schema, a file that is not SQLite, an empty or missing file for browsing, a directory, a
// location that cannot be created and a file of the wrong kind (the parts of a sharded study
// where complete runs are expected, and the other way round) are refused and left as they were;
// a new file gets the schema and its marks (run_database_test.h).

#include <optional>

#include <gtest/gtest.h>

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QFileInfo>

#include "app/store/run_database.h"
#include "tests/app/store/run_database_test.h"

namespace koopinv::app::run_database_testing {
namespace {

// 2. Refusals -----------------------------------------------------------------------------------

/// Opening `path` throws InputError naming the path with `reason` in its message, and leaves the
/// file, or its absence, exactly as it was (no journal or WAL left behind either).
void expectRefused(const QString& path, RunDatabase::Access access, const QString& reason) {
  static const char* const kNames[] = {"create", "existing", "shard", "shardInput", "inspect"};
  SCOPED_TRACE(path.toStdString() + " (" + kNames[static_cast<int>(access)] + ")");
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
    expectRefused(file(), access, QStringLiteral("schema version 99 is newer than this koopinv's (4): use a newer koopinv"));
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

// A file holds complete runs or the parts of a sharded study, never both: a shard file is refused
// where complete runs are read or stored, a database of complete runs where parts are stored or
// merged; db check (inspect) opens both and tells them apart.
TEST_F(RunDatabaseTest, AShardFileAndADatabaseOfCompleteRunsAreKeptApart) {
  storeParts(file("shard.sqlite"), handMadeParts(QStringLiteral("s"), utc(0), 2));
  RunDatabase(file("runs.sqlite"), RunDatabase::Access::create).storeRun(handMadeRun(QStringLiteral("s"), utc(0)));
  { RunDatabase empty(file("empty.sqlite"), RunDatabase::Access::shard); }

  const QString holdsParts = QStringLiteral(
      "holds the parts of a sharded study (koopinv run --shard); assemble them with 'koopinv db merge OUT.sqlite SHARD...' first");
  expectRefused(file("shard.sqlite"), RunDatabase::Access::create, holdsParts);
  expectRefused(file("shard.sqlite"), RunDatabase::Access::existing, holdsParts);
  expectRefused(file("runs.sqlite"), RunDatabase::Access::shard,
                QStringLiteral("holds complete runs; koopinv run --shard stores its parts in a shard file of their own (--db shard-I.sqlite)"));
  expectRefused(file("runs.sqlite"), RunDatabase::Access::shardInput,
                QStringLiteral("holds complete runs, not the parts of a sharded study: koopinv db merge assembles the shard files of koopinv run --shard"));
  expectRefused(file("empty.sqlite"), RunDatabase::Access::shardInput,
                QStringLiteral("holds no parts of a sharded study (koopinv run --shard I/N --db FILE stores them)"));
  expectRefused(file("missing.sqlite"), RunDatabase::Access::shardInput, QStringLiteral("no such database"));
  expectRefused(file("missing.sqlite"), RunDatabase::Access::inspect, QStringLiteral("no such database"));

  // A new shard file is created like a database; one without parts yet takes parts and runs.
  { RunDatabase created(file("new-shard.sqlite"), RunDatabase::Access::shard); }
  EXPECT_EQ(RawFile(file("new-shard.sqlite")).integer("PRAGMA user_version"), RunDatabase::kSchemaVersion);
  { RunDatabase again(file("empty.sqlite"), RunDatabase::Access::create); }

  const DatabaseCheck shard = RunDatabase(file("shard.sqlite"), RunDatabase::Access::inspect).check();
  EXPECT_TRUE(shard.ok());
  EXPECT_EQ(shard.parts, 2);
  EXPECT_EQ(shard.runs, 0);
  EXPECT_EQ(shard.cases, 8);
  const DatabaseCheck runs = RunDatabase(file("runs.sqlite"), RunDatabase::Access::inspect).check();
  EXPECT_EQ(runs.parts, 0);
  EXPECT_EQ(runs.runs, 1);
  EXPECT_EQ(RunDatabase(file("shard.sqlite"), RunDatabase::Access::shardInput).listParts().size(), 2u);
}

// Two processes opening one new file, one for parts and one for runs: the first to store decides
// the kind, and the other's store is refused inside its transaction with nothing written.
TEST_F(RunDatabaseTest, TheFirstStoreDecidesTheKindOfANewFile) {
  RunDatabase shard(file(), RunDatabase::Access::shard);
  RunDatabase runs(file(), RunDatabase::Access::create);
  shard.storePart(handMadeParts(QStringLiteral("s"), utc(0), 2).front());
  const TableCounts before = tableCounts(file());
  try {
    runs.storeRun(handMadeRun(QStringLiteral("s"), utc(0)));
    ADD_FAILURE() << "a run was stored beside parts";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), file());
    EXPECT_TRUE(error.reason().startsWith(QStringLiteral("holds the parts of a sharded study"))) << error.what();
  }
  bool given = false;
  EXPECT_THROW(runs.storeRuns([&]() -> std::optional<StoredRun> {
    if (given) return std::nullopt;
    given = true;
    return handMadeRun(QStringLiteral("s"), utc(0));
  }),
               InputError);
  EXPECT_EQ(tableCounts(file()), before);

  RunDatabase otherRuns(file("other.sqlite"), RunDatabase::Access::create);
  RunDatabase otherShard(file("other.sqlite"), RunDatabase::Access::shard);
  otherRuns.storeRun(handMadeRun(QStringLiteral("s"), utc(0)));
  try {
    otherShard.storePart(handMadeParts(QStringLiteral("s"), utc(0), 2).front());
    ADD_FAILURE() << "a part was stored beside complete runs";
  } catch (const InputError& error) {
    EXPECT_TRUE(error.reason().startsWith(QStringLiteral("holds complete runs"))) << error.what();
  }
  EXPECT_EQ(tableCounts(file("other.sqlite")), (TableCounts{1, 2, 2 * kMetricsPerEntry, 10}));
}

}  // namespace
}  // namespace koopinv::app::run_database_testing
