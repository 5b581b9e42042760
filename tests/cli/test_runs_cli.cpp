// SPDX-License-Identifier: GPL-3.0-or-later
// The run database end to end: the real koopinv binary storing into, browsing and checking a
// real database file in a temporary directory of each test, while SQLite's own C API looks
// inside the file as another program would.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include <gtest/gtest.h>

#include "tests/support/files.h"

#include "tests/support/raw_sqlite_file.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QSysInfo>
#include <QTemporaryDir>
#include <QtEndian>

#include <sqlite3.h>

namespace {

using koopinv::testing::fileBytes;
using koopinv::testing::writeFile;

using namespace std::chrono_literals;
using koopinv::testing::RawFile;

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// Whether `koopinv run` renders a report after storing. These tests are about the database:
/// they turn reports off (--no-report) where the binary has them, to keep the runs fast.
bool runRendersReports() {
  static const bool renders = [] {
    QProcess help;
    help.start(QStringLiteral(KOOPINV_BINARY), {QStringLiteral("run"), QStringLiteral("--help")});
    EXPECT_TRUE(help.waitForFinished(60000));
    return help.readAllStandardOutput().contains("--no-report");
  }();
  return renders;
}

/// The environment of every koopinv process: KOOPINV_DB and the working directory point into
/// a temporary directory of this test process, so a command without --db never touches a
/// database outside it.
std::unique_ptr<QProcess> newProcess(QStringList arguments) {
  if (arguments.value(0) == QStringLiteral("run") && runRendersReports()) arguments << QStringLiteral("--no-report");
  static const QTemporaryDir scratch;
  auto process = std::make_unique<QProcess>();
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.insert(QStringLiteral("KOOPINV_DB"), scratch.filePath(QStringLiteral("default.sqlite")));
  process->setProcessEnvironment(environment);
  process->setWorkingDirectory(scratch.path());
  process->setProgram(QStringLiteral(KOOPINV_BINARY));
  process->setArguments(arguments);
  return process;
}

Outcome finish(QProcess& process) {
  EXPECT_TRUE(process.waitForFinished(120000)) << process.arguments().join(' ').toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
          process.readAllStandardError()};
}

/// Runs koopinv to the end; `setUp` may change the environment and working directory first.
Outcome koopinv(const QStringList& arguments, const std::function<void(QProcess&)>& setUp = {}) {
  const std::unique_ptr<QProcess> process = newProcess(arguments);
  if (setUp) setUp(*process);
  process->start();
  return finish(*process);
}

using Places = std::map<QString, QString>;

/// `text` with each placeholder {name} replaced by its place.
QString fill(QString text, const Places& places) {
  for (const auto& [name, value] : places) text.replace(QLatin1Char('{') + name + QLatin1Char('}'), value);
  return text;
}

/// "runs show 1 --db {db}" as arguments: split at spaces, placeholders filled.
QStringList words(const QString& text, const Places& places = {}) {
  QStringList result = text.split(QLatin1Char(' '), Qt::SkipEmptyParts);
  for (QString& word : result) word = fill(word, places);
  return result;
}

QJsonObject parseObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << ": " << bytes.left(200).toStdString();
  return document.object();
}

std::vector<std::int64_t> runIds(const QJsonArray& runs) {
  std::vector<std::int64_t> ids;
  for (const QJsonValue& run : runs) ids.push_back(run[QStringLiteral("run_id")].toInteger(-1));
  return ids;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}


constexpr const char* kSeries[] = {"t", "y_d", "u", "y", "y_clean"};

class RunsCli : public ::testing::Test {
 protected:
  QString path(const QString& name) const { return dir_.filePath(name); }
  const QString& db() const { return db_; }

  /// koopinv with `--db` this test's database.
  Outcome koopinvDb(QStringList arguments) const { return koopinv(arguments << QStringLiteral("--db") << db_); }

  /// Stores runs; returns their ids, as `run --json` reports them.
  std::vector<std::int64_t> store(const QString& arguments) const {
    const Outcome run = koopinvDb(words(QStringLiteral("run ") + arguments + QStringLiteral(" --json")));
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    return runIds(parseObject(run.out)[QStringLiteral("runs")].toArray());
  }

  QJsonObject showJson(std::int64_t id) const {
    const Outcome show = koopinvDb({QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--json")});
    EXPECT_EQ(show.exitCode, 0) << show.err.toStdString();
    return parseObject(show.out)[QStringLiteral("run")].toObject();
  }

  QJsonArray listJson(const QString& options = {}) const {
    const Outcome list = koopinvDb(words(QStringLiteral("runs list --json ") + options));
    EXPECT_EQ(list.exitCode, 0) << list.err.toStdString();
    return parseObject(list.out)[QStringLiteral("runs")].toArray();
  }

  QJsonObject checkJson() const {
    const Outcome check = koopinvDb({QStringLiteral("db"), QStringLiteral("check"), QStringLiteral("--json")});
    EXPECT_EQ(check.exitCode, 0) << check.err.toStdString() << check.out.toStdString();
    const QJsonObject result = parseObject(check.out);
    EXPECT_EQ(result[QStringLiteral("integrity")].toString(), QStringLiteral("ok"));
    EXPECT_EQ(result[QStringLiteral("schema_version")].toInt(), 2);  // the current schema
    return result;
  }

  /// A built-in study edited by `edit`, written to a file of this test.
  QString studyFile(const QString& name, const std::function<void(QJsonObject&)>& edit) const {
    const Outcome shown = koopinv({QStringLiteral("studies"), QStringLiteral("show"), name});
    EXPECT_EQ(shown.exitCode, 0);
    QJsonObject study = parseObject(shown.out);
    edit(study);
    const QString file = path(QStringLiteral("study.json"));
    writeFile(file, QJsonDocument(study).toJson());
    return file;
  }

 private:
  QTemporaryDir dir_;
  QString db_ = dir_.filePath(QStringLiteral("runs.sqlite"));
};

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

    // Every run that is visible is whole: all its cases, each with its metrics and 5 equally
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
      EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics WHERE run_id = ?1", id), 5 * kCases);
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

// 9. Browsing ------------------------------------------------------------------------------------

TEST_F(RunsCli, ListIsNewestFirstAndFiltersByStudySinceAndLimit) {
  // One process per run: each starts after the previous one finished.
  const std::int64_t a = store(QStringLiteral("paper-nominal")).at(0);
  const std::int64_t b = store(QStringLiteral("paper-disturbed --seed 7")).at(0);
  const std::int64_t c = store(QStringLiteral("paper-disturbed --seed 8")).at(0);
  const QJsonArray all = listJson();
  ASSERT_EQ(runIds(all), (std::vector<std::int64_t>{c, b, a}));
  const QJsonObject first = all[0].toObject();
  EXPECT_EQ(first[QStringLiteral("study")].toString(), QStringLiteral("paper-disturbed"));
  EXPECT_EQ(first[QStringLiteral("seed")].toInteger(), 8);
  EXPECT_EQ(first[QStringLiteral("status")].toString(), QStringLiteral("ok"));
  EXPECT_EQ(first[QStringLiteral("cases")][0][QStringLiteral("label")].toString(), QStringLiteral("default"));
  EXPECT_EQ(first[QStringLiteral("cases")][0][QStringLiteral("max_abs_error")].toDouble(),
            showJson(c)[QStringLiteral("cases")][0][QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble());
  const QString startedB = all[1][QStringLiteral("started_at")].toString();
  EXPECT_TRUE(QDateTime::fromString(startedB, Qt::ISODateWithMs).isValid()) << startedB.toStdString();

  EXPECT_EQ(runIds(listJson(QStringLiteral("--study paper-disturbed"))), (std::vector<std::int64_t>{c, b}));
  EXPECT_EQ(runIds(listJson(QStringLiteral("--study paper-nominal"))), (std::vector<std::int64_t>{a}));
  EXPECT_EQ(runIds(listJson(QStringLiteral("--study nothing"))), std::vector<std::int64_t>{});
  EXPECT_EQ(runIds(listJson(QStringLiteral("--since ") + startedB)), (std::vector<std::int64_t>{c, b}));  // inclusive
  EXPECT_EQ(runIds(listJson(QStringLiteral("--since 2000-01-01"))), (std::vector<std::int64_t>{c, b, a}));
  EXPECT_EQ(runIds(listJson(QStringLiteral("--since 2999-01-01T08:00:00"))), std::vector<std::int64_t>{});
  EXPECT_EQ(runIds(listJson(QStringLiteral("--limit 2"))), (std::vector<std::int64_t>{c, b}));
  EXPECT_EQ(runIds(listJson(QStringLiteral("--study paper-nominal --since 2000-01-01 --limit 1"))), (std::vector<std::int64_t>{a}));
  const Outcome text = koopinvDb(words(QStringLiteral("runs list")));
  ASSERT_EQ(text.exitCode, 0) << text.err.toStdString();
  const QStringList lines = QString::fromUtf8(text.out).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
  ASSERT_EQ(lines.size(), 4);
  EXPECT_TRUE(QRegularExpression(QStringLiteral("^ +id  started \\(UTC\\) +study +seed  status  max_abs_error per case$")).match(lines[0]).hasMatch())
      << lines[0].toStdString();
  const auto row = [](std::int64_t id, const char* study, int seed) {
    return QRegularExpression(QStringLiteral("^ *%1  \\d{4}-\\d\\d-\\d\\d \\d\\d:\\d\\d:\\d\\d  %2 +%3  ok +default [0-9.e+-]+$")
                                  .arg(id)
                                  .arg(QLatin1String(study))
                                  .arg(seed));
  };
  EXPECT_TRUE(row(c, "paper-disturbed", 8).match(lines[1]).hasMatch()) << lines[1].toStdString();
  EXPECT_TRUE(row(b, "paper-disturbed", 7).match(lines[2]).hasMatch()) << lines[2].toStdString();
  EXPECT_TRUE(row(a, "paper-nominal", 1).match(lines[3]).hasMatch()) << lines[3].toStdString();
  const Outcome none = koopinvDb(words(QStringLiteral("runs list --study nothing")));
  EXPECT_EQ(none.exitCode, 0);
  EXPECT_TRUE(none.out.endsWith("(no runs)\n")) << none.out.toStdString();
}

TEST_F(RunsCli, ALimitBeyondTheRangeOfIntDoesNotWrapAround) {
  // Refused, or it lists everything; 2^32 must not become 0 runs, nor 2^32 + 1 one run.
  const std::vector<std::int64_t> ids = store(QStringLiteral("paper-nominal --seeds 1-2"));
  for (const char* limit : {"4294967296", "4294967297"}) {
    const Outcome list = koopinvDb({QStringLiteral("runs"), QStringLiteral("list"), QStringLiteral("--json"), QStringLiteral("--limit"), QLatin1String(limit)});
    if (list.exitCode == 2) {
      EXPECT_TRUE(list.err.contains("--limit: expected")) << list.err.toStdString();
    } else {
      EXPECT_EQ(runIds(parseObject(list.out)[QStringLiteral("runs")].toArray()).size(), ids.size()) << "--limit " << limit;
    }
  }
}

TEST_F(RunsCli, ShowGivesBackEveryFieldOfTheRun) {
  const Outcome run = koopinvDb(words(QStringLiteral("run paper-monte-carlo --seed 3 --threads 2 --json")));
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject computed = parseObject(run.out)[QStringLiteral("runs")][0].toObject();
  const std::int64_t id = computed[QStringLiteral("run_id")].toInteger(-1);
  const QJsonObject shown = showJson(id);

  QStringList keys = shown.keys();
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, words(QStringLiteral("cases code_dirty code_version command compiler compute_seconds eigen_version "
                                       "finished_at host measurement qt_version run_id seed source sqlite_version started_at status "
                                       "study study_document threads wall_seconds")));
  EXPECT_EQ(shown[QStringLiteral("run_id")].toInteger(), id);
  EXPECT_EQ(shown[QStringLiteral("study")].toString(), QStringLiteral("paper-monte-carlo"));
  EXPECT_EQ(shown[QStringLiteral("seed")].toInteger(), 3);
  EXPECT_EQ(shown[QStringLiteral("status")].toString(), QStringLiteral("ok"));
  EXPECT_EQ(shown[QStringLiteral("source")].toString(), QStringLiteral("built-in"));
  EXPECT_EQ(shown[QStringLiteral("threads")].toInt(), 2);
  const QString command = QStringLiteral("koopinv run paper-monte-carlo --seed 3 --threads 2 --json --db ") + db() +
                          (runRendersReports() ? QStringLiteral(" --no-report") : QString());
  EXPECT_EQ(shown[QStringLiteral("command")].toString(), command);
  const QDateTime started = QDateTime::fromString(shown[QStringLiteral("started_at")].toString(), Qt::ISODateWithMs);
  const QDateTime finished = QDateTime::fromString(shown[QStringLiteral("finished_at")].toString(), Qt::ISODateWithMs);
  EXPECT_TRUE(started.isValid() && finished.isValid());
  EXPECT_LE(started, finished);
  EXPECT_LE(std::abs(started.secsTo(QDateTime::currentDateTimeUtc())), 120);
  EXPECT_GE(shown[QStringLiteral("wall_seconds")].toDouble(-1), 0.0);
  EXPECT_GT(shown[QStringLiteral("compute_seconds")].toDouble(-1), 0.0);
  EXPECT_TRUE(shown[QStringLiteral("code_dirty")].isBool());
  EXPECT_FALSE(shown[QStringLiteral("code_version")].toString().isEmpty());
  EXPECT_TRUE(shown[QStringLiteral("eigen_version")].toString().startsWith(QStringLiteral("3.")));
  EXPECT_EQ(shown[QStringLiteral("qt_version")].toString(), QString::fromLatin1(qVersion()));
  EXPECT_EQ(shown[QStringLiteral("sqlite_version")].toString(), QString::fromLatin1(sqlite3_libversion()));
  EXPECT_FALSE(shown[QStringLiteral("compiler")].toString().isEmpty());
  EXPECT_EQ(shown[QStringLiteral("host")].toString(), QSysInfo::machineHostName());
  const Outcome check = koopinv({QStringLiteral("run"), QStringLiteral("paper-monte-carlo"), QStringLiteral("--check"), QStringLiteral("--json")});
  EXPECT_EQ(shown[QStringLiteral("study_document")].toObject(), parseObject(check.out)[QStringLiteral("studies")][0].toObject());

  // The stored cases are the computed ones, number for number, with the overrides as written.
  const QJsonArray cases = shown[QStringLiteral("cases")].toArray();
  const QJsonArray computedCases = computed[QStringLiteral("cases")].toArray();
  ASSERT_EQ(cases.size(), 3);
  ASSERT_EQ(computedCases.size(), 3);
  for (int i = 0; i < 3; ++i) {
    QJsonObject c = cases[i].toObject();
    EXPECT_EQ(c.take(QStringLiteral("overrides")).toObject(),
              (QJsonObject{{QStringLiteral("identification"), QJsonObject{{QStringLiteral("repetitions"), i == 0 ? 1 : 5 * i}}}}));
    EXPECT_EQ(c, computedCases[i].toObject()) << "case " << i;
  }

  const Outcome text = koopinvDb({QStringLiteral("runs"), QStringLiteral("show"), QString::number(id)});
  ASSERT_EQ(text.exitCode, 0) << text.err.toStdString();
  for (const QString& expected :
       {QStringLiteral("run %1: paper-monte-carlo, seed 3, ok (built-in)\n").arg(id),
        QStringLiteral("  started %1 UTC, wall ").arg(started.toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"))),
        QStringLiteral(" on 2 thread(s)\n"),
        QStringLiteral("  command: %1\n").arg(command),
        QStringLiteral("  code %1").arg(shown[QStringLiteral("code_version")].toString()),
        QStringLiteral("SQLite %1").arg(QString::fromLatin1(sqlite3_libversion())),
        QStringLiteral("; host %1\n").arg(QSysInfo::machineHostName()),
        QStringLiteral("  case M=5 {\"identification\":{\"repetitions\":5}}: koopman, ok, "),
        QStringLiteral("    K: "), QStringLiteral("    singular values: "), QStringLiteral("    max_abs_error "),
        QStringLiteral("sample_max_abs_error "), QStringLiteral("  study document: {\"cases\":[")})
    EXPECT_TRUE(QString::fromUtf8(text.out).contains(expected)) << "lacks: " << expected.toStdString() << "\n" << text.out.left(2000).toStdString();
}

TEST_F(RunsCli, DiffShowsTheSeedAndTheMetricsSideBySide) {
  const std::vector<std::int64_t> ids = store(QStringLiteral("paper-disturbed --seeds 7-8"));
  ASSERT_EQ(ids.size(), 2u);
  const Outcome diff = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[1]), QStringLiteral("--json")});
  EXPECT_EQ(diff.exitCode, 0) << diff.err.toStdString();  // differences are the answer, not a failure
  const QJsonObject result = parseObject(diff.out);
  EXPECT_EQ(result[QStringLiteral("parameters")].toArray(),
            (QJsonArray{QJsonObject{{QStringLiteral("path"), QStringLiteral("seed")}, {QStringLiteral("a"), 7}, {QStringLiteral("b"), 8}}}));
  EXPECT_EQ(result[QStringLiteral("environment")].toArray(), QJsonArray{});
  const QJsonObject metricsA = showJson(ids[0])[QStringLiteral("cases")][0][QStringLiteral("metrics")].toObject();
  const QJsonObject metricsB = showJson(ids[1])[QStringLiteral("cases")][0][QStringLiteral("metrics")].toObject();
  const QJsonArray rows = result[QStringLiteral("metrics")].toArray();
  ASSERT_EQ(rows.size(), 5);
  int differing = 0;
  for (const QJsonValue& row : rows) {
    const QString name = row[QStringLiteral("name")].toString();
    EXPECT_EQ(row[QStringLiteral("case")].toString(), QStringLiteral("default"));
    EXPECT_EQ(row[QStringLiteral("a")], metricsA[name]) << name.toStdString();
    EXPECT_EQ(row[QStringLiteral("b")], metricsB[name]) << name.toStdString();
    EXPECT_EQ(row[QStringLiteral("change")].toDouble(), metricsB[name].toDouble() - metricsA[name].toDouble()) << name.toStdString();
    differing += row[QStringLiteral("change")].toDouble() != 0.0;
  }
  EXPECT_GT(differing, 0);  // the disturbance differs with the seed

  const Outcome text = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[1])});
  EXPECT_EQ(text.exitCode, 0);
  const QString out = QString::fromUtf8(text.out);
  EXPECT_TRUE(out.contains(QStringLiteral("parameters that differ:\n  seed: 7 -> 8\ncode and environment that differ: none\n"))) << out.toStdString();
  EXPECT_TRUE(QRegularExpression(QStringLiteral("\n  default +max_abs_error +[0-9.e-]+ +[0-9.e-]+  [+-][0-9.e-]+ \\(x[0-9.]+\\)\n")).match(out).hasMatch())
      << out.toStdString();

  const Outcome self = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[0]), QStringLiteral("--json")});
  EXPECT_EQ(self.exitCode, 0);
  const QJsonObject same = parseObject(self.out);
  EXPECT_EQ(same[QStringLiteral("parameters")].toArray(), QJsonArray{});
  EXPECT_EQ(same[QStringLiteral("environment")].toArray(), QJsonArray{});
  for (const QJsonValue& row : same[QStringLiteral("metrics")].toArray()) {
    if (!row[QStringLiteral("a")].isNull()) {
      EXPECT_EQ(row[QStringLiteral("change")].toDouble(-1), 0.0);
    }
  }
  const Outcome selfText = koopinvDb({QStringLiteral("runs"), QStringLiteral("diff"), QString::number(ids[0]), QString::number(ids[0])});
  EXPECT_EQ(selfText.exitCode, 0);
  EXPECT_TRUE(selfText.out.contains("parameters that differ: none\n")) << selfText.out.toStdString();
}

/// A CSV export: one row of numbers per line after the header; the label column, if any, first.
struct Csv {
  QByteArray header;
  std::vector<QByteArray> labels;
  std::vector<std::vector<double>> columns;  // t, y_d, u, y, y_clean
};

Csv parseCsv(const QByteArray& text, bool withLabel) {
  Csv csv;
  csv.columns.resize(5);
  QList<QByteArray> lines = text.split('\n');
  EXPECT_TRUE(lines.last().isEmpty());  // ends with a newline
  lines.removeLast();
  csv.header = lines.takeFirst();
  for (const QByteArray& line : lines) {
    const QList<QByteArray> fields = line.split(',');
    EXPECT_EQ(fields.size(), withLabel ? 6 : 5) << line.toStdString();
    if (withLabel) csv.labels.push_back(fields.first());
    for (int i = 0; i < 5; ++i) {
      const QByteArray field = fields.value(i + (withLabel ? 1 : 0));
      char* end = nullptr;
      csv.columns[i].push_back(std::strtod(field.constData(), &end));
      EXPECT_EQ(*end, '\0') << field.toStdString();
    }
  }
  return csv;
}

TEST_F(RunsCli, ExportWritesTheStoredSeriesToTheBit) {
  const std::int64_t id = store(QStringLiteral("paper-monte-carlo")).at(0);
  const QString idText = QString::number(id);
  const QStringList labels{QStringLiteral("M=1"), QStringLiteral("M=5"), QStringLiteral("M=10")};
  RawFile raw(db());

  const Outcome all = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText});
  ASSERT_EQ(all.exitCode, 0) << all.err.toStdString();
  const Csv csv = parseCsv(all.out, true);
  EXPECT_EQ(csv.header, "case,t,y_d,u,y,y_clean");
  const std::size_t samples = raw.series(id, labels[0], "t").size();
  ASSERT_EQ(samples, 10001u);  // horizon 100 at step 0.01
  ASSERT_EQ(csv.labels.size(), 3 * samples);

  const Outcome json = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--format"), QStringLiteral("json")});
  ASSERT_EQ(json.exitCode, 0) << json.err.toStdString();
  const QJsonObject exported = parseObject(json.out);
  EXPECT_EQ(exported[QStringLiteral("run_id")].toInteger(), id);
  EXPECT_EQ(exported[QStringLiteral("study")].toString(), QStringLiteral("paper-monte-carlo"));
  const QJsonArray jsonCases = exported[QStringLiteral("cases")].toArray();
  ASSERT_EQ(jsonCases.size(), 3);

  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE(labels[c].toStdString());
    EXPECT_EQ(jsonCases[c][QStringLiteral("label")].toString(), labels[c]);
    const auto offset = static_cast<std::ptrdiff_t>(c * samples);
    EXPECT_TRUE(std::all_of(csv.labels.begin() + offset, csv.labels.begin() + offset + static_cast<std::ptrdiff_t>(samples),
                            [&](const QByteArray& label) { return label == labels[c].toUtf8(); }));
    for (int s = 0; s < 5; ++s) {
      const std::vector<double> stored = raw.series(id, labels[c], kSeries[s]);
      const std::vector<double> fromCsv(csv.columns[s].begin() + offset, csv.columns[s].begin() + offset + static_cast<std::ptrdiff_t>(samples));
      std::vector<double> fromJson;
      for (const QJsonValue& v : jsonCases[c][QLatin1String(kSeries[s])].toArray()) fromJson.push_back(v.toDouble(std::nan("")));
      EXPECT_TRUE(sameBits(fromCsv, stored)) << kSeries[s];
      EXPECT_TRUE(sameBits(fromJson, stored)) << kSeries[s];
    }
  }

  // One case: no label column; the same numbers.
  const Outcome one = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--case"), QStringLiteral("M=5")});
  ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
  const Csv single = parseCsv(one.out, false);
  EXPECT_EQ(single.header, "t,y_d,u,y,y_clean");
  for (int s = 0; s < 5; ++s) EXPECT_TRUE(sameBits(single.columns[s], raw.series(id, labels[1], kSeries[s]))) << kSeries[s];

  // -o FILE writes what stdout would get, and says so on stderr.
  for (const QString& format : {QStringLiteral("csv"), QStringLiteral("json")}) {
    const QString file = path(QStringLiteral("export.") + format);
    const Outcome written = koopinvDb({QStringLiteral("runs"), QStringLiteral("export"), idText, QStringLiteral("--format"), format, QStringLiteral("-o"), file});
    ASSERT_EQ(written.exitCode, 0) << written.err.toStdString();
    EXPECT_TRUE(written.out.isEmpty());
    EXPECT_EQ(written.err, (QStringLiteral("koopinv: wrote ") + file + QLatin1Char('\n')).toUtf8());
    EXPECT_EQ(fileBytes(file), format == QStringLiteral("csv") ? all.out : json.out);
  }
}

TEST_F(RunsCli, DeleteRemovesTheRunAndNothingElse) {
  const std::vector<std::int64_t> ids = store(QStringLiteral("paper-nominal --seeds 1-3"));
  ASSERT_EQ(ids.size(), 3u);
  const Outcome removed = koopinvDb({QStringLiteral("runs"), QStringLiteral("delete"), QString::number(ids[0]), QString::number(ids[2])});
  ASSERT_EQ(removed.exitCode, 0) << removed.err.toStdString();
  EXPECT_EQ(removed.out, QStringLiteral("deleted run %1\ndeleted run %2\n").arg(ids[0]).arg(ids[2]).toUtf8());
  const Outcome show = koopinvDb({QStringLiteral("runs"), QStringLiteral("show"), QString::number(ids[0])});
  EXPECT_EQ(show.exitCode, 2);
  EXPECT_TRUE(show.err.contains(QStringLiteral("run %1: no such run in %2").arg(ids[0]).arg(db()).toUtf8())) << show.err.toStdString();
  EXPECT_EQ(runIds(listJson()), std::vector<std::int64_t>{ids[1]});
  RawFile raw(db());
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases"), 1);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM metrics"), 5);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM series"), 5);
  EXPECT_EQ(raw.integer("SELECT count(*) FROM cases WHERE run_id = ?1", ids[1]), 1);
  checkJson();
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
     "koopinv: error: {newer}: schema version 99 is newer than this koopinv's (2): use a newer koopinv\n", "{newer}"},
    {"run into newer schema", "run paper-nominal --db {newer}", "{newer}: schema version 99 is newer than this koopinv's (2)", "{newer}"},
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
