// SPDX-License-Identifier: GPL-3.0-or-later
// Output a person reads: runs list within 120 columns after a study of 260 cases (--wide: all of
// them), the compact table of a run with many entries, runs show --study as a study file that
// replays the run bit for bit, and study documents with a matrix row per line.

#include <gtest/gtest.h>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {
namespace {

QStringList words(const QString& line) { return line.split(QLatin1Char(' '), Qt::SkipEmptyParts); }

QStringList lines(const QByteArray& text) { return QString::fromUtf8(text).split(QLatin1Char('\n'), Qt::SkipEmptyParts); }

TEST(ReadableOutput, RunsListKeepsALineWithin120ColumnsAndWideShowsEveryCase) {
  const QTemporaryDir dir;
  ASSERT_EQ(koopinvIn(dir.path(), words(QStringLiteral("run paper-sweep paper-nominal --no-report --db r.sqlite"))).exitCode, 0);
  const Outcome list = koopinvIn(dir.path(), words(QStringLiteral("runs list --db r.sqlite")));
  ASSERT_EQ(list.exitCode, 0) << list.err.toStdString();
  const QStringList shown = lines(list.out);
  ASSERT_EQ(shown.size(), 3);  // the header and two runs
  for (const QString& line : shown) EXPECT_LE(line.size(), 120) << line.toStdString();
  // The sweep's 260 cases as their count, the best and the worst, each with its case.
  EXPECT_TRUE(shown[2].contains(QStringLiteral("paper-sweep"))) << shown[2].toStdString();
  EXPECT_TRUE(shown[2].contains(QStringLiteral("260: "))) << shown[2].toStdString();
  EXPECT_TRUE(shown[2].contains(QStringLiteral("(N=2 dt=0.05)"))) << shown[2].toStdString();  // the worst
  EXPECT_TRUE(shown[1].endsWith(QStringLiteral("default 8.721e-12"))) << shown[1].toStdString();  // one case: as it is

  const Outcome wide = koopinvIn(dir.path(), words(QStringLiteral("runs list --db r.sqlite --wide")));
  const QStringList all = lines(wide.out);
  ASSERT_EQ(all.size(), 3);
  EXPECT_GT(all[2].size(), 2000);
  EXPECT_EQ(all[2].count(QStringLiteral(" dt=")), 260);
}

TEST(ReadableOutput, AStudyOfManyEntriesPrintsOneRowPerCaseAndAColumnPerReference) {
  const QTemporaryDir dir;
  const Outcome run = koopinvIn(dir.path(), words(QStringLiteral("run generalization --no-store")));
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QStringList shown = lines(run.out);
  const qsizetype header = shown.indexOf(QRegularExpression(QStringLiteral("^  case +rank +residual +smooth step +fast step +multisine$")));
  ASSERT_GE(header, 0) << run.out.toStdString();
  EXPECT_TRUE(shown[header + 1].contains(QRegularExpression(QStringLiteral("^  sine-trained \\(paper\\) +2/42 +1.406e-11 +0.2398 +0.3958 +0.6284$"))))
      << shown[header + 1].toStdString();
  EXPECT_TRUE(shown[header + 9].contains(QRegularExpression(QStringLiteral("^  causal inverse +- +- +diverged +diverged +diverged$"))))
      << shown[header + 9].toStdString();
  EXPECT_FALSE(run.out.contains("rms_error")) << "no metric lines per entry";
  // Five entries or fewer keep the full lines.
  EXPECT_TRUE(koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --no-store"))).out.contains("rms_error"));
}

TEST(ReadableOutput, RunsShowStudyPrintsAStudyFileThatReplaysTheRunBitForBit) {
  const QTemporaryDir dir;
  ASSERT_EQ(koopinvIn(dir.path(), words(QStringLiteral("run paper-disturbed --no-report --db r.sqlite"))).exitCode, 0);
  const Outcome study = koopinvIn(dir.path(), words(QStringLiteral("runs show 1 --study --db r.sqlite")));
  ASSERT_EQ(study.exitCode, 0) << study.err.toStdString();
  EXPECT_TRUE(study.out.contains("\n    \"A\": [\n      [0, 1, 0, 0],\n")) << study.out.left(600).toStdString();
  QFile file(dir.filePath(QStringLiteral("again.json")));
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(study.out);
  file.close();
  const Outcome again = koopinvIn(dir.path(), words(QStringLiteral("run again.json --no-report --db r.sqlite --json")));
  ASSERT_EQ(again.exitCode, 0) << again.err.toStdString();
  const QJsonObject first = jsonObject(koopinvIn(dir.path(), words(QStringLiteral("runs show 1 --json --db r.sqlite"))).out);
  const QJsonObject second = jsonObject(koopinvIn(dir.path(), words(QStringLiteral("runs show 2 --json --db r.sqlite"))).out);
  const QJsonObject a = first[QStringLiteral("run")].toObject()[QStringLiteral("cases")].toArray()[0].toObject();
  const QJsonObject b = second[QStringLiteral("run")].toObject()[QStringLiteral("cases")].toArray()[0].toObject();
  // The JSON numbers are the shortest texts that read back to the same doubles: equal texts, equal bits.
  EXPECT_EQ(QJsonDocument(a[QStringLiteral("K")].toArray()).toJson(), QJsonDocument(b[QStringLiteral("K")].toArray()).toJson());
  EXPECT_EQ(QJsonDocument(a[QStringLiteral("metrics")].toObject()).toJson(), QJsonDocument(b[QStringLiteral("metrics")].toObject()).toJson());
  EXPECT_EQ(koopinvIn(dir.path(), words(QStringLiteral("runs show 1 --study --json --db r.sqlite"))).exitCode, 2);
}

TEST(ReadableOutput, RunCheckWritesTheResolvedStudyWithAMatrixRowPerLine) {
  const QTemporaryDir dir;
  const Outcome check = koopinvIn(dir.path(), words(QStringLiteral("run generalization --check")));
  ASSERT_EQ(check.exitCode, 0) << check.err.toStdString();
  EXPECT_TRUE(check.out.contains("\n      [-1, -4, -5.5, -3.5]\n")) << check.out.left(800).toStdString();
  EXPECT_TRUE(check.out.contains("\"B\": [0, 0, 0, 1]"));
  EXPECT_TRUE(QJsonDocument::fromJson(check.out).isObject());
  const Outcome show = koopinvIn(dir.path(), words(QStringLiteral("studies show generalization")));
  EXPECT_TRUE(show.out.contains("\n      [0, 1, 0, 0],\n")) << show.out.left(600).toStdString();
}

// Every command and subcommand prints its usage for --help and exits 0, before it reads its
// arguments (no database, no run id needed).
TEST(ReadableOutput, EveryCommandTakesHelp) {
  const QTemporaryDir dir;
  for (const char* command : {"run", "report", "compare", "runs", "runs list", "runs show", "runs diff", "runs export",
                              "runs delete", "db", "db check", "db merge", "studies", "design", "simulate-rig", "identify",
                              "feedforward", "plot"}) {
    SCOPED_TRACE(command);
    const QString line = QString::fromLatin1(command);
    const Outcome help = koopinvIn(dir.path(), words(line + QStringLiteral(" --help")));
    EXPECT_EQ(help.exitCode, 0) << help.err.toStdString();
    EXPECT_TRUE(help.out.startsWith("Usage: koopinv " + line.section(QLatin1Char(' '), 0, 0).toUtf8())) << help.out.left(200).toStdString();
    EXPECT_TRUE(help.err.isEmpty()) << help.err.toStdString();
  }
}

}  // namespace
}  // namespace koopinv::testing
