// SPDX-License-Identifier: GPL-3.0-or-later
// The run database end to end, browsing: `runs list` newest first with its filters and limit,
// and `runs show` giving back every field of a stored run (runs_cli.h).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/runs_cli.h"

#include <QDateTime>
#include <QJsonArray>
#include <QJsonObject>
#include <QRegularExpression>
#include <QSysInfo>

#include <sqlite3.h>

namespace koopinv::testing::runs_cli {
namespace {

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
                                       "finished_at host measurement merged_from qt_version run_id seed source sqlite_version started_at status "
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
        QStringLiteral("sample_max_abs_error "), QStringLiteral("  the resolved study, a study file that replays the run: koopinv runs show %1 --study\n").arg(id)})
    EXPECT_TRUE(QString::fromUtf8(text.out).contains(expected)) << "lacks: " << expected.toStdString() << "\n" << text.out.left(2000).toStdString();
}

}  // namespace
}  // namespace koopinv::testing::runs_cli
