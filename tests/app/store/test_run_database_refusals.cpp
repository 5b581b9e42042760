// SPDX-License-Identifier: GPL-3.0-or-later
// The run database on real SQLite files, the refusals: another application's database, a newer
// schema, a file that is not SQLite, an empty or missing file for browsing, a directory and a
// location that cannot be created are refused and left as they were; a new file gets the
// schema and its marks (run_database_test.h).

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

}  // namespace
}  // namespace koopinv::app::run_database_testing
