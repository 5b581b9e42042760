// SPDX-License-Identifier: GPL-3.0-or-later
// The run database end to end, errors: every bad use of `runs` and `db` (and of `run` with a
// database it cannot use) exits with 2 and its message, and leaves the file as it was
// (runs_cli.h).

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/runs_cli.h"
#include "tests/support/files.h"
#include "tests/support/raw_sqlite_file.h"

#include <QByteArray>
#include <QFileInfo>
#include <QTemporaryDir>

namespace koopinv::testing::runs_cli {
namespace {

// 10. Errors -------------------------------------------------------------------------------------

/// One bad use of the database commands: the command line and the message on stderr, with
/// {db} (a koopinv database holding run 1), {text}, {foreign}, {newer} and {missing} for the
/// files of the test, and the file that must be left exactly as it was.
struct BadUse {
  const char* name;
  const char* arguments;
  const char* message;
  const char* untouched;
};

constexpr BadUse kBadUses[] = {
    {"show unknown id", "runs show 999 --db {db}", "koopinv: error: run 999: no such run in {db}\n", "{db}"},
    {"diff unknown id", "runs diff 1 999 --db {db}", "koopinv: error: run 999: no such run in {db}\n", "{db}"},
    {"export unknown id", "runs export 999 --db {db}", "koopinv: error: run 999: no such run in {db}\n", "{db}"},
    {"delete unknown id", "runs delete 1 999 --db {db}", "koopinv: error: run 999: no such run in {db}; nothing was deleted\n", "{db}"},
    {"export unknown case", "runs export 1 --case nope --db {db}", "koopinv: error: --case: no case 'nope' in run 1 (its cases: default)\n", "{db}"},
    {"list missing database", "runs list --db {missing}",
     "koopinv: error: {missing}: no such database (koopinv run creates it; --db PATH or KOOPINV_DB choose another)\n", "{missing}"},
    {"check missing database", "db check --db {missing}", "{missing}: no such database", "{missing}"},
    {"list text file", "runs list --db {text}", "koopinv: error: {text}: not an SQLite database (file is not a database)\n", "{text}"},
    {"run into text file", "run paper-nominal --db {text}", "koopinv: error: {text}: not an SQLite database", "{text}"},
    {"list foreign database", "runs list --db {foreign}",
     "koopinv: error: {foreign}: not a koopinv database (application_id 0x00000000, expected 0x4b4f4f50); the file is left as it was\n", "{foreign}"},
    {"run into foreign database", "run paper-nominal --db {foreign}", "{foreign}: not a koopinv database (application_id 0x00000000", "{foreign}"},
    {"list newer schema", "runs list --db {newer}",
     "koopinv: error: {newer}: schema version 99 is newer than this koopinv's (4): use a newer koopinv\n", "{newer}"},
    {"run into newer schema", "run paper-nominal --db {newer}", "{newer}: schema version 99 is newer than this koopinv's (4)", "{newer}"},
    {"run into impossible location", "run paper-nominal --db /proc/x.sqlite",
     "koopinv: error: /proc/x.sqlite: cannot open or create the database here", "/proc/x.sqlite"},
    {"bad since", "runs list --since yesterday --db {db}",
     "koopinv: error: --since: expected a date such as 2026-12-01 or 2026-12-01T08:00:00, got 'yesterday'\n", "{db}"},
    {"bad since date", "runs list --since 2026-13-01 --db {db}", "--since: expected a date such as 2026-12-01 or 2026-12-01T08:00:00, got '2026-13-01'", "{db}"},
    {"zero limit", "runs list --limit 0 --db {db}", "koopinv: error: --limit: expected a positive integer, got '0'\n", "{db}"},
    {"negative limit", "runs list --limit -1 --db {db}", "--limit: expected a positive integer, got '-1'", "{db}"},
    {"word limit", "runs list --limit ten --db {db}", "--limit: expected a positive integer, got 'ten'", "{db}"},
    {"bad format", "runs export 1 --format xml --db {db}", "koopinv: error: --format: expected csv or json, got 'xml'\n", "{db}"},
    {"word id show", "runs show first --db {db}", "koopinv: error: runs show: expected a positive integer, got 'first'\n", "{db}"},
    {"word id diff", "runs diff 1 2x --db {db}", "runs diff: expected a positive integer, got '2x'", "{db}"},
    {"word id export", "runs export 1.5 --db {db}", "runs export: expected a positive integer, got '1.5'", "{db}"},
    {"word id delete", "runs delete 1 x --db {db}", "runs delete: expected a positive integer, got 'x'", "{db}"},
};

class BadUseTest : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BadUseTest, ExitsWith2AndItsMessageAndLeavesTheFileAsItWas) {
  const BadUse& use = kBadUses[GetParam()];
  QTemporaryDir dir;
  const Places places{{QStringLiteral("db"), dir.filePath(QStringLiteral("runs.sqlite"))},
                                          {QStringLiteral("text"), dir.filePath(QStringLiteral("notes.txt"))},
                                          {QStringLiteral("foreign"), dir.filePath(QStringLiteral("foreign.sqlite"))},
                                          {QStringLiteral("newer"), dir.filePath(QStringLiteral("newer.sqlite"))},
                                          {QStringLiteral("missing"), dir.filePath(QStringLiteral("missing.sqlite"))}};
  ASSERT_EQ(koopinv(words(QStringLiteral("run paper-nominal --db {db}"), places)).exitCode, 0);
  writeFile(places.at(QStringLiteral("text")), "id,seed\n1,7\nnot a database, but long enough to look like a header.\n");
  RawFile(places.at(QStringLiteral("foreign")), true).execute("CREATE TABLE notes (body TEXT); INSERT INTO notes VALUES ('keep');");
  RawFile(places.at(QStringLiteral("newer")), true)  // koopinv's mark, a newer schema
      .execute("PRAGMA application_id = 1263488848; PRAGMA user_version = 99; CREATE TABLE runs (id);");
  const QString untouched = fill(QString::fromLatin1(use.untouched), places);
  const std::optional<QByteArray> before = fileBytes(untouched);
  ASSERT_EQ(before.has_value(), untouched != places.at(QStringLiteral("missing")) && !untouched.startsWith(QStringLiteral("/proc")));

  const Outcome outcome = koopinv(words(QString::fromLatin1(use.arguments), places));
  EXPECT_EQ(outcome.exitCode, 2);
  const QString message = fill(QString::fromLatin1(use.message), places);
  EXPECT_TRUE(QString::fromUtf8(outcome.err).contains(message)) << outcome.err.toStdString() << "expected: " << message.toStdString();
  EXPECT_TRUE(outcome.out.isEmpty()) << outcome.out.toStdString();  // nothing was computed or listed
  EXPECT_EQ(fileBytes(untouched), before);
  EXPECT_EQ(QFileInfo::exists(untouched), before.has_value());
  // The database still holds its run.
  const Outcome list = koopinv(words(QStringLiteral("runs list --json --db {db}"), places));
  EXPECT_EQ(runIds(parseObject(list.out)[QStringLiteral("runs")].toArray()), std::vector<std::int64_t>{1});
}

INSTANTIATE_TEST_SUITE_P(Database, BadUseTest, ::testing::Range<std::size_t>(0, std::size(kBadUses)), [](const auto& info) {
  std::string name = kBadUses[info.param].name;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
});

}  // namespace
}  // namespace koopinv::testing::runs_cli
