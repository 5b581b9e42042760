// SPDX-License-Identifier: GPL-3.0-or-later
// The run database end to end, storing: runs of two processes at once into one new file, a
// process killed while storing, the run id `run` reports, and which file a run goes to (--db,
// then KOOPINV_DB, then the working directory). The real koopinv binary writes a real database
// file in a temporary directory of each test, while SQLite's own C API looks inside the file as
// another program would (runs_cli.h).

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/runs_cli.h"
#include "tests/support/raw_sqlite_file.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonObject>
#include <QProcess>

namespace koopinv::testing::runs_cli {
namespace {

using namespace std::chrono_literals;

// 7. Two processes at once -----------------------------------------------------------------------

TEST_F(RunsCli, TwoProcessesStoringIntoOneNewFileAtOnceKeepEveryRun) {
  // Both open the not yet existing file at the same moment: one creates the schema, the other
  // waits for it; then their transactions interleave under the busy timeout.
  const QStringList arguments = words(QStringLiteral("run paper-nominal --seeds 1-20 --json --db ") + db());
  const std::unique_ptr<QProcess> a = newProcess(arguments), b = newProcess(arguments);
  a->start();
  b->start();
  const Outcome outA = finish(*a), outB = finish(*b);
  ASSERT_EQ(outA.exitCode, 0) << outA.err.toStdString();
  ASSERT_EQ(outB.exitCode, 0) << outB.err.toStdString();
  std::vector<std::int64_t> reported = runIds(parseObject(outA.out)[QStringLiteral("runs")].toArray());
  const std::vector<std::int64_t> fromB = runIds(parseObject(outB.out)[QStringLiteral("runs")].toArray());
  reported.insert(reported.end(), fromB.begin(), fromB.end());
  const std::vector<std::int64_t> listed = runIds(listJson());
  EXPECT_EQ(listed.size(), 40u);
  EXPECT_EQ(std::set<std::int64_t>(listed.begin(), listed.end()).size(), 40u);  // unique
  EXPECT_EQ(std::set<std::int64_t>(listed.begin(), listed.end()), std::set<std::int64_t>(reported.begin(), reported.end()));
  const QJsonObject check = checkJson();
  EXPECT_EQ(check[QStringLiteral("runs")].toInteger(), 40);
  EXPECT_EQ(check[QStringLiteral("cases")].toInteger(), 40);
}

// 8. SIGKILL while storing -----------------------------------------------------------------------

/// What a file looks like from outside; equal states mean "not written since".
struct FileState {
  bool exists = false;
  std::uintmax_t size = 0;
  std::filesystem::file_time_type written;
  bool operator==(const FileState&) const = default;
};

FileState fileState(const QString& path) {
  std::error_code error;
  const std::filesystem::path p(path.toStdString());
  FileState state;
  state.exists = std::filesystem::exists(p, error);
  if (state.exists) {
    state.size = std::filesystem::file_size(p, error);
    state.written = std::filesystem::last_write_time(p, error);
  }
  return state;
}

TEST_F(RunsCli, AProcessKilledWhileStoringLeavesOnlyCompleteRuns) {
  // A long horizon makes each run large (3 cases x 5 series x 300001 samples: 36 MB), so storing
  // one takes a few hundred milliseconds and a kill lands inside a transaction; a small operator
  // (N = 5) keeps the computing short. The runs are all computed before the first is stored, so
  // the kill delay is counted from the moment storing begins (the write-ahead log is written
  // for the first time since the process started): it does not depend on how fast this machine
  // computes. 10 runs (360 MB) take longer to store than the longest delay even on a fast disk.
  constexpr int kRuns = 10, kCases = 3;
  const QString study = studyFile(QStringLiteral("paper-nominal"), [](QJsonObject& s) {
    QJsonObject tracking = s[QStringLiteral("tracking")].toObject(), op = s[QStringLiteral("operator")].toObject();
    tracking[QStringLiteral("horizon")] = 3000;
    op[QStringLiteral("N")] = 5;
    s[QStringLiteral("tracking")] = tracking;
    s[QStringLiteral("operator")] = op;
    s[QStringLiteral("cases")] = QJsonArray{QJsonObject{{QStringLiteral("label"), QStringLiteral("a")}},
                                            QJsonObject{{QStringLiteral("label"), QStringLiteral("b")}},
                                            QJsonObject{{QStringLiteral("label"), QStringLiteral("c")}}};
  });
  const std::vector<std::int64_t> earlier = store(QStringLiteral("paper-nominal"));
  ASSERT_EQ(earlier.size(), 1u);
  const std::vector<double> earlierU = RawFile(db()).series(earlier[0], QStringLiteral("default"), "u");

  qint64 stored = 0;  // runs of the study file in the database
  for (const int delay : {150, 400, 900}) {
    SCOPED_TRACE("kill " + std::to_string(delay) + " ms after storing began");
    const QString wal = db() + QStringLiteral("-wal");
    const FileState before = fileState(wal);
    const std::unique_ptr<QProcess> process =
        newProcess(words(QStringLiteral("run %1 --seeds 1-%2 --threads 2 --db %3").arg(study).arg(kRuns).arg(db())));
    process->start();
    ASSERT_TRUE(process->waitForStarted());
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    for (FileState now = fileState(wal); !(now.exists && now.size > 0 && now != before); now = fileState(wal)) {
      ASSERT_FALSE(process->waitForFinished(2)) << "finished before storing was seen: " << process->readAllStandardError().toStdString();
      ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    }
    ASSERT_FALSE(process->waitForFinished(delay)) << "the process finished before the kill; make the runs larger";
    process->kill();  // SIGKILL
    ASSERT_TRUE(process->waitForFinished(10000));
    EXPECT_EQ(process->exitStatus(), QProcess::CrashExit);

    // The next opener rolls the unfinished transaction back; the file is sound.
    const QJsonObject check = checkJson();
    const QJsonArray listed = listJson();
    const qint64 now = listed.size() - 1;
    std::cout << "[   KILL   ] " << delay << " ms after storing began: " << now - stored << " of " << kRuns
              << " runs stored (" << now << " in the file)" << std::endl;
    EXPECT_GE(now, stored) << "runs stored earlier were lost";
    EXPECT_LT(now - stored, kRuns) << "the kill did not land in the middle of the sequence";
    stored = now;
    EXPECT_EQ(check[QStringLiteral("runs")].toInteger(), 1 + stored);
    EXPECT_EQ(check[QStringLiteral("cases")].toInteger(), 1 + kCases * stored);

    // Every run that is visible is whole: all its cases, each with its 7 metrics and 5 equally
    // long series of the full length.
    RawFile raw(db());
    for (const std::int64_t id : runIds(listed)) {
      if (id == earlier[0]) continue;
      SCOPED_TRACE("run " + std::to_string(id));
      const QJsonArray cases = showJson(id)[QStringLiteral("cases")].toArray();
      ASSERT_EQ(cases.size(), kCases);
      for (const QJsonValue& c : cases) {
        EXPECT_EQ(c[QStringLiteral("status")].toString(), QStringLiteral("ok"));
        EXPECT_TRUE(c[QStringLiteral("metrics")].isObject());
        EXPECT_EQ(c[QStringLiteral("K")].toArray().size(), 12);  // 2 N + r
      }
      EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics WHERE run_id = ?1", id), 7 * kCases);  // kTrackingMetrics
      EXPECT_EQ(raw.integer("SELECT count(*) FROM cases c WHERE c.run_id = ?1 AND "
                            "(SELECT count(*) FROM series s WHERE s.case_id = c.id) = 5", id), kCases);
      // Every series of the run whole: 3000 / 0.01 + 1 samples of 8 bytes.
      EXPECT_EQ(raw.integer("SELECT count(*) FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = ?1 "
                            "AND s.count = 300001 AND length(s.data) = 8 * s.count", id), 5 * kCases);
    }
    EXPECT_EQ(raw.integer("SELECT count(*) FROM series WHERE case_id NOT IN (SELECT id FROM cases)"), 0);
    EXPECT_TRUE(sameBits(raw.series(earlier[0], QStringLiteral("default"), "u"), earlierU));
  }
  // The file takes new runs after the kills.
  EXPECT_EQ(store(QStringLiteral("paper-nominal --seed 2")).size(), 1u);
  EXPECT_EQ(checkJson()[QStringLiteral("runs")].toInteger(), 2 + stored);
}

TEST_F(RunsCli, RunReportsTheIdItStoredUnder) {
  const Outcome run = koopinvDb(words(QStringLiteral("run paper-nominal paper-disturbed --seeds 4-5 --json")));
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonArray runs = parseObject(run.out)[QStringLiteral("runs")].toArray();
  ASSERT_EQ(runs.size(), 4);
  const std::vector<std::int64_t> ids = runIds(runs);
  std::vector<std::int64_t> listed = runIds(listJson());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, (std::vector<std::int64_t>{ids.begin(), ids.end()}));
  for (const QJsonValue& r : runs) {
    const QJsonObject shown = showJson(r[QStringLiteral("run_id")].toInteger());
    EXPECT_EQ(shown[QStringLiteral("study")], r[QStringLiteral("study")]);
    EXPECT_EQ(shown[QStringLiteral("seed")], r[QStringLiteral("seed")]);
  }
  const Outcome text = koopinvDb(words(QStringLiteral("run paper-nominal")));
  ASSERT_EQ(text.exitCode, 0);
  EXPECT_TRUE(text.out.contains(QStringLiteral("  stored as run %1 in %2\n").arg(ids.back() + 1).arg(db()).toUtf8())) << text.out.toStdString();
}

TEST_F(RunsCli, TheDatabaseComesFromDbThenKoopinvDbThenTheWorkingDirectory) {
  const QString fromEnvironment = path(QStringLiteral("environment.sqlite"));
  const QString workingDirectory = path(QStringLiteral("here"));
  ASSERT_TRUE(QDir().mkpath(workingDirectory));
  const auto environment = [&](bool withVariable) {
    return [=](QProcess& process) {
      QProcessEnvironment e = process.processEnvironment();
      if (withVariable) e.insert(QStringLiteral("KOOPINV_DB"), fromEnvironment); else e.remove(QStringLiteral("KOOPINV_DB"));
      process.setProcessEnvironment(e);
      process.setWorkingDirectory(workingDirectory);
    };
  };
  // --no-store stores nothing: no file is even created.
  const Outcome nothing = koopinv(words(QStringLiteral("run paper-nominal --no-store --json")), environment(true));
  ASSERT_EQ(nothing.exitCode, 0) << nothing.err.toStdString();
  EXPECT_TRUE(parseObject(nothing.out)[QStringLiteral("runs")][0][QStringLiteral("run_id")].isNull());
  EXPECT_FALSE(QFileInfo::exists(fromEnvironment));
  const Outcome both = koopinv(words(QStringLiteral("run paper-nominal --no-store --db ") + db()), environment(true));
  EXPECT_EQ(both.exitCode, 2);
  EXPECT_TRUE(both.err.contains("--db and --no-store: expected one of them, got both")) << both.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(db()));
  const QString here = workingDirectory + QStringLiteral("/koopinv.sqlite");
  EXPECT_FALSE(QFileInfo::exists(here));

  EXPECT_EQ(koopinv(words(QStringLiteral("run paper-nominal --db ") + db()), environment(true)).exitCode, 0);
  EXPECT_TRUE(QFileInfo::exists(db()));
  EXPECT_FALSE(QFileInfo::exists(fromEnvironment));
  EXPECT_EQ(koopinv(words(QStringLiteral("run paper-nominal")), environment(true)).exitCode, 0);
  EXPECT_TRUE(QFileInfo::exists(fromEnvironment));
  EXPECT_FALSE(QFileInfo::exists(here));
  EXPECT_EQ(koopinv(words(QStringLiteral("run paper-nominal")), environment(false)).exitCode, 0);
  EXPECT_TRUE(QFileInfo(here).isFile());
}

}  // namespace
}  // namespace koopinv::testing::runs_cli
