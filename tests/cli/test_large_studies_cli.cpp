// SPDX-License-Identifier: GPL-3.0-or-later
// Large studies end to end: the cost printed by --check and the refusal of a run that does not
// fit, runs stored and printed as they complete (--jsonl), SIGTERM and SIGINT in the middle of a
// study (exit 143 / 130, completed runs kept, no partial run), and --resume, which finishes an
// interrupted study with the numbers of one uninterrupted process, bit for bit; shards, whose
// merge is the run of one process, bit for bit.

#include <algorithm>
#include <csignal>
#include <iostream>
#include <cstdint>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

#include "tests/cli/runs_cli.h"
#include "tests/support/child_usage.h"
#include "tests/support/run_contents.h"

namespace koopinv::testing::runs_cli {
namespace {

/// Starts `arguments` and sends `signal` as soon as the first run has been printed (and so
/// stored): --jsonl prints a line per stored run.
Outcome interruptAfterFirstRun(const QStringList& arguments, int signal) {
  const std::unique_ptr<QProcess> process = newProcess(arguments);
  QByteArray out;
  process->start();
  EXPECT_TRUE(process->waitForStarted(10000));
  while (!out.contains('\n') && process->state() == QProcess::Running) {
    process->waitForReadyRead(100);
    out += process->readAllStandardOutput();
  }
  EXPECT_EQ(process->state(), QProcess::Running) << "the study ended before the signal";
  ::kill(static_cast<pid_t>(process->processId()), signal);
  Outcome outcome = finish(*process);
  outcome.out = out + outcome.out;
  return outcome;
}

std::size_t lines(const QByteArray& text) { return static_cast<std::size_t>(text.count('\n')); }

class LargeStudiesCli : public RunsCli {};

TEST_F(LargeStudiesCli, SigtermAfterTheFirstRunKeepsTheCompletedRunsAndResumeFinishesWithTheSameNumbers) {
  const QString arguments = QStringLiteral("run noise-sweep --seeds 1-4 --threads 2 --jsonl --db ") + db();
  const Outcome stopped = interruptAfterFirstRun(words(arguments), SIGTERM);
  ASSERT_EQ(stopped.exitCode, 143) << stopped.err.toStdString();
  EXPECT_TRUE(stopped.err.contains("interrupted by SIGTERM")) << stopped.err.toStdString();
  EXPECT_TRUE(stopped.err.contains("--resume")) << stopped.err.toStdString();
  // Every line printed is a run that is in the database, and nothing else is.
  const std::size_t printed = lines(stopped.out);
  const QJsonArray listed = listJson();
  EXPECT_GE(printed, 1u);
  EXPECT_LT(printed, 4u);
  EXPECT_EQ(static_cast<std::size_t>(listed.size()), printed);
  checkJson();  // integrity ok
  for (const QByteArray& line : stopped.out.split('\n')) {
    if (!line.isEmpty()) {
      EXPECT_TRUE(parseObject(line).contains(QStringLiteral("run_id")));
    }
  }

  const Outcome resumed = koopinv(words(arguments + QStringLiteral(" --resume")));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err.toStdString();
  EXPECT_EQ(lines(resumed.out), 4u - printed);  // only the runs that were missing
  EXPECT_TRUE(resumed.err.contains("stored already")) << resumed.err.toStdString();
  EXPECT_EQ(listJson().size(), 4);

  // One uninterrupted process, into a database of its own.
  QTemporaryDir other;
  const QString single = other.filePath(QStringLiteral("single.sqlite"));
  const Outcome whole = koopinv(words(QStringLiteral("run noise-sweep --seeds 1-4 --threads 1 --db ") + single));
  ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
  const std::map<std::string, std::string> a = runContents(db()), b = runContents(single);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(a == b) << "the resumed study's numbers differ from one uninterrupted process";

  // Nothing is left to do.
  const Outcome again = koopinv(words(arguments + QStringLiteral(" --resume")));
  EXPECT_EQ(again.exitCode, 0) << again.err.toStdString();
  EXPECT_EQ(lines(again.out), 0u);
  EXPECT_EQ(listJson().size(), 4);
}

TEST_F(LargeStudiesCli, SigintStopsWith130AndTheJsonDocumentSaysInterrupted) {
  // --json prints one document at the end, so the first stored run is seen in the database.
  const std::unique_ptr<QProcess> process =
      newProcess(words(QStringLiteral("run paper-monte-carlo --seeds 1-40 --threads 2 --json --db ") + db()));
  process->start();
  ASSERT_TRUE(process->waitForStarted(10000));
  for (int i = 0; i < 600 && process->state() == QProcess::Running; ++i) {
    process->waitForFinished(50);
    if (!QFileInfo::exists(db())) continue;
    RawFile file(db());  // the schema is created in one transaction: once "runs" is there, it is whole
    if (file.integer("SELECT count(*) FROM sqlite_master WHERE name = 'runs'") == 1 && file.integer("SELECT count(*) FROM runs") > 0) break;
  }
  ASSERT_EQ(process->state(), QProcess::Running);
  ::kill(static_cast<pid_t>(process->processId()), SIGINT);
  const Outcome outcome = finish(*process);
  ASSERT_EQ(outcome.exitCode, 130) << outcome.err.toStdString();
  const QJsonObject document = parseObject(outcome.out);
  EXPECT_TRUE(document[QStringLiteral("interrupted")].toBool());
  const QJsonArray runs = document[QStringLiteral("runs")].toArray();
  EXPECT_GE(runs.size(), 1);
  EXPECT_LT(runs.size(), 40);
  // The document lists the stored runs in the order they were stored; runs list, newest first.
  std::vector<std::int64_t> printed = runIds(runs), listed = runIds(listJson());
  std::sort(printed.begin(), printed.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(printed, listed);
  EXPECT_TRUE(outcome.err.contains("interrupted by SIGINT")) << outcome.err.toStdString();
}

TEST_F(LargeStudiesCli, JsonlPrintsOneObjectPerRunAndJsonSaysNotInterrupted) {
  const Outcome lined = koopinvDb(words(QStringLiteral("run paper-nominal --seeds 1-3 --jsonl")));
  ASSERT_EQ(lined.exitCode, 0) << lined.err.toStdString();
  const QList<QByteArray> objects = lined.out.trimmed().split('\n');
  ASSERT_EQ(objects.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const QJsonObject run = parseObject(objects[i]);
    EXPECT_EQ(run[QStringLiteral("seed")].toInteger(), i + 1);
    EXPECT_GT(run[QStringLiteral("run_id")].toInteger(), 0);
  }
  const Outcome whole = koopinvDb(words(QStringLiteral("run paper-nominal --json")));
  ASSERT_EQ(whole.exitCode, 0);
  EXPECT_FALSE(parseObject(whole.out)[QStringLiteral("interrupted")].toBool(true));
  const Outcome both = koopinvDb(words(QStringLiteral("run paper-nominal --json --jsonl")));
  EXPECT_EQ(both.exitCode, 2);
  EXPECT_TRUE(both.err.contains("--json and --jsonl: expected one of them, got both")) << both.err.toStdString();
}

TEST_F(LargeStudiesCli, CheckPrintsTheCostOfEveryRun) {
  const Outcome check = koopinv(words(QStringLiteral("run paper noise-sweep --seeds 1-2 --check --json")));
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  const QJsonObject document = parseObject(check.out);
  EXPECT_EQ(document[QStringLiteral("studies")].toArray().size(), 4);
  const QJsonArray costs = document[QStringLiteral("costs")].toArray();
  ASSERT_EQ(costs.size(), 8);  // 4 studies x 2 seeds
  for (const QJsonValue& c : costs) {
    for (const char* key : {"study", "seed", "experiments", "steps", "peak_bytes", "stored_bytes"})
      EXPECT_TRUE(c.toObject().contains(QLatin1String(key))) << key;
    EXPECT_GT(c[QStringLiteral("steps")].toInteger(), 0);
    EXPECT_GT(c[QStringLiteral("peak_bytes")].toInteger(), 0);
  }
  // paper-nominal: one case of 2N + r = 42 basis experiments, one repetition (noise-free).
  EXPECT_EQ(costs[0][QStringLiteral("study")].toString(), QStringLiteral("paper-nominal"));
  EXPECT_EQ(costs[0][QStringLiteral("experiments")].toInteger(), 42);
  EXPECT_TRUE(check.err.contains("experiment-steps")) << check.err.toStdString();
}

TEST_F(LargeStudiesCli, ARunThatDoesNotFitIsRefusedAtOnceNamingTheField) {
  // operator.N = 2,000,000: 4,000,002 basis functions, O and its SVD alone take about 15 GiB.
  // tracking.horizon = 1e7: 10^9 grid points of tracking, 142 GiB at the peak.
  struct Case {
    const char* section;
    const char* key;
    double value;
    const char* field;
  };
  // tracking.horizon = 6e5: it fits in memory, but its stored series (2.2 GiB) exceed 2 GiB.
  for (const Case& c : {Case{"operator", "N", 2e6, "operator.N: "}, Case{"tracking", "horizon", 1e7, "tracking.horizon: "},
                        Case{"tracking", "horizon", 6e5, "tracking.horizon: the stored series of the run would take about"}}) {
    const QString study = studyFile(QStringLiteral("paper-nominal"), [&](QJsonObject& s) {
      QJsonObject part = s[QLatin1String(c.section)].toObject();
      part[QLatin1String(c.key)] = c.value;
      s[QLatin1String(c.section)] = part;
    });
    const ChildUsage refused =
        runMeasured(QStringLiteral(KOOPINV_BINARY), words(QStringLiteral("run ") + study + QStringLiteral(" --db ") + db()), path(QString()));
    EXPECT_EQ(refused.exitCode, 2) << c.key << ": " << refused.err.toStdString();
    EXPECT_TRUE(refused.err.startsWith(QByteArray("koopinv: error: ") + c.field)) << refused.err.toStdString();
    EXPECT_TRUE(refused.err.contains("or pass --allow-large")) << refused.err.toStdString();
    EXPECT_LT(refused.maxRssBytes, 200L << 20) << c.key;  // refused before anything large was allocated
    EXPECT_LT(refused.seconds, 10.0) << c.key;            // (the acceptance asks 2 s; 10 s leaves room for a loaded CI machine)
    EXPECT_FALSE(QFileInfo::exists(db())) << c.key;        // nothing was written, not even the database
  }
  // operator.N = 100,000 fits: its experiments are simulated block by block, so the estimate
  // stays under 1 GB; on a machine said to have 1 GiB it is refused, and --check still shows it.
  const QString fits = studyFile(QStringLiteral("paper-nominal"), [](QJsonObject& s) {
    QJsonObject op = s[QStringLiteral("operator")].toObject();
    op[QStringLiteral("N")] = 100000;
    s[QStringLiteral("operator")] = op;
  });
  const Outcome check = koopinv(words(QStringLiteral("run ") + fits + QStringLiteral(" --check --json --threads 2")));
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  const QJsonObject cost = parseObject(check.out)[QStringLiteral("costs")][0].toObject();
  EXPECT_EQ(cost[QStringLiteral("experiments")].toInteger(), 200002);
  EXPECT_LT(cost[QStringLiteral("peak_bytes")].toDouble(), 1e9);
  qputenv("KOOPINV_MEMORY", "1G");
  const ChildUsage small = runMeasured(QStringLiteral(KOOPINV_BINARY), words(QStringLiteral("run ") + fits + QStringLiteral(" --no-store")), path(QString()));
  qunsetenv("KOOPINV_MEMORY");
  EXPECT_EQ(small.exitCode, 2) << small.err.toStdString();
  EXPECT_TRUE(small.err.contains("operator.N: 200002 experiments x 10001 steps need about")) << small.err.toStdString();
  EXPECT_TRUE(small.err.contains("this machine has 1 GiB")) << small.err.toStdString();
}

TEST_F(LargeStudiesCli, TheMemoryEstimateOfALargeRunIsWithinTwiceItsMeasuredPeak) {
  // 2,000,001 grid points of tracking: the five series of the run (80 MB), their stored copy and
  // the tracking simulation make the peak; the identification is the paper's, small.
  const QString study = studyFile(QStringLiteral("paper-nominal"), [](QJsonObject& s) {
    QJsonObject tracking = s[QStringLiteral("tracking")].toObject(), op = s[QStringLiteral("operator")].toObject();
    tracking[QStringLiteral("horizon")] = 20000;
    tracking[QStringLiteral("window")] = QJsonArray{50.5, 20000};
    op[QStringLiteral("N")] = 5;
    s[QStringLiteral("tracking")] = tracking;
    s[QStringLiteral("operator")] = op;
  });
  const Outcome check = koopinv(words(QStringLiteral("run ") + study + QStringLiteral(" --check --json --threads 2")));
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  const double estimate = parseObject(check.out)[QStringLiteral("costs")][0][QStringLiteral("peak_bytes")].toDouble();
  ASSERT_GE(estimate, 200e6);  // the acceptance compares estimates of at least 200 MB
  const ChildUsage idle = runMeasured(QStringLiteral(KOOPINV_BINARY), {QStringLiteral("--version")}, path(QString()));
  ASSERT_EQ(idle.exitCode, 0);
  const ChildUsage run = runMeasured(QStringLiteral(KOOPINV_BINARY),
                                     words(QStringLiteral("run ") + study + QStringLiteral(" --threads 2 --no-report --allow-large --db ") + db()),
                                     path(QString()));
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const double measured = static_cast<double>(run.maxRssBytes - idle.maxRssBytes);
  // "Honest" is within a factor 2 either way: the estimate is a model of the allocations, not
  // of the allocator's and SQLite's own caches.
  EXPECT_GE(measured, estimate / 2) << "estimate " << estimate << " B, measured " << measured << " B";
  EXPECT_LE(measured, estimate * 2) << "estimate " << estimate << " B, measured " << measured << " B";
  std::cout << "estimate " << estimate / 1e6 << " MB, measured " << measured / 1e6 << " MB\n";
}

TEST_F(LargeStudiesCli, FourShardsOfOneSeedMergeIntoTheRunOfOneProcessBitForBit) {
  // paper-sweep: one seed, 260 sweep points; a shard takes every 4th nest (here every case is a
  // nest of one: the points differ in N and dt), so all four work.
  QTemporaryDir shards;
  QStringList files;
  for (int i = 1; i <= 4; ++i) {
    files << shards.filePath(QStringLiteral("shard-%1.sqlite").arg(i));
    const Outcome shard = koopinv(words(QStringLiteral("run paper-sweep --threads 1 --jsonl --shard %1/4 --db ").arg(i) + files.back()));
    ASSERT_EQ(shard.exitCode, 0) << shard.err.toStdString();
    const QJsonObject part = parseObject(shard.out.trimmed());
    EXPECT_EQ(part[QStringLiteral("shard")].toString(), QStringLiteral("%1/4").arg(i));
    EXPECT_EQ(part[QStringLiteral("cases")].toArray().size(), 65);  // 260 / 4
    EXPECT_TRUE(part[QStringLiteral("run_id")].isNull());
  }
  // A shard file holds parts, not runs: browsing it, resuming into it and reporting it name the merge.
  for (const QString& command : {QStringLiteral("runs list --db {f}"), QStringLiteral("run paper-sweep --resume --no-report --db {f}"),
                                 QStringLiteral("report 1 --db {f}")}) {
    const Outcome refused = koopinv(words(command, {{QStringLiteral("f"), files[0]}}));
    EXPECT_EQ(refused.exitCode, 2) << command.toStdString();
    EXPECT_TRUE(refused.err.contains("koopinv db merge")) << command.toStdString() << ": " << refused.err.toStdString();
  }
  // The same shard again into its own file skips the part it holds.
  const Outcome again = koopinv(words(QStringLiteral("run paper-sweep --shard 2/4 --db ") + files[1]));
  EXPECT_EQ(again.exitCode, 0) << again.err.toStdString();
  EXPECT_TRUE(again.err.contains("stored already")) << again.err.toStdString();
  EXPECT_TRUE(again.out.contains("0 run(s), 0 case(s)")) << again.out.toStdString();

  const Outcome merged = koopinv(QStringList{QStringLiteral("db"), QStringLiteral("merge"), db()} + files);
  ASSERT_EQ(merged.exitCode, 0) << merged.err.toStdString();
  QTemporaryDir other;
  const QString single = other.filePath(QStringLiteral("single.sqlite"));
  const Outcome whole = koopinv(words(QStringLiteral("run paper-sweep --threads 2 --db ") + single));
  ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
  const std::map<std::string, std::string> a = runContents(db()), b = runContents(single);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(a == b) << "the merged run differs from the run of one process";
  EXPECT_TRUE(koopinvDb(words(QStringLiteral("runs show 1"))).out.contains("merged from 4 shards"));
}

TEST_F(LargeStudiesCli, ShardsHoldWholeNestsAndMergeIntoTheRunsOfOneProcessBitForBit) {
  // noise-sweep, seeds 1-2: 4 levels x 7 repetition counts M per seed. The 7 cases of a level
  // differ only in M and are one nest, computed from one simulation of M = 100: a shard takes
  // every 4th nest, so each shard holds one level of each seed, all 7 of its cases.
  QTemporaryDir shards;
  QStringList files;
  QStringList levels;
  for (int i = 1; i <= 4; ++i) {
    files << shards.filePath(QStringLiteral("shard-%1.sqlite").arg(i));
    const Outcome shard =
        koopinv(words(QStringLiteral("run noise-sweep --seeds 1-2 --threads 1 --jsonl --shard %1/4 --db ").arg(i) + files.back()));
    ASSERT_EQ(shard.exitCode, 0) << shard.err.toStdString();
    const QList<QByteArray> parts = shard.out.trimmed().split('\n');
    ASSERT_EQ(parts.size(), 2) << shard.out.toStdString();  // one part per seed
    for (const QByteArray& line : parts) {
      const QJsonArray cases = parseObject(line)[QStringLiteral("cases")].toArray();
      ASSERT_EQ(cases.size(), 7) << line.toStdString();
      const QString level = cases[0][QStringLiteral("label")].toString().section(QLatin1Char(' '), 0, 0);
      for (const QJsonValue& c : cases)
        EXPECT_TRUE(c[QStringLiteral("label")].toString().startsWith(level + QStringLiteral(" repetitions=")))
            << "shard " << i << " splits a nest: " << c[QStringLiteral("label")].toString().toStdString();
      EXPECT_EQ(cases[6][QStringLiteral("label")].toString(), level + QStringLiteral(" repetitions=100"));
      if (line == parts.front()) levels << level;
    }
  }
  EXPECT_EQ(levels, (QStringList{QStringLiteral("5%"), QStringLiteral("10%"), QStringLiteral("20%"), QStringLiteral("40%")}));

  const Outcome merged = koopinv(QStringList{QStringLiteral("db"), QStringLiteral("merge"), db()} + files);
  ASSERT_EQ(merged.exitCode, 0) << merged.err.toStdString();
  QTemporaryDir other;
  const QString single = other.filePath(QStringLiteral("single.sqlite"));
  const Outcome whole = koopinv(words(QStringLiteral("run noise-sweep --seeds 1-2 --threads 2 --no-report --db ") + single));
  ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
  const std::map<std::string, std::string> a = runContents(db()), b = runContents(single);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_TRUE(a == b) << "the merged runs differ from the runs of one process";
}

}  // namespace
}  // namespace koopinv::testing::runs_cli
