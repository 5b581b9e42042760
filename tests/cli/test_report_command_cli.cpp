// SPDX-License-Identifier: GPL-3.0-or-later
// Reports end to end, the command: `koopinv report` with its formats and refusals, and the
// report options of `koopinv run` (--no-report, --no-store, the default --out), on the short
// paper-nominal study (report_cli.h).

#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QTemporaryDir>

#include "tests/cli/report_cli.h"
#include "tests/support/koopinv_process.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

namespace koopinv::testing::report_cli {
namespace {

// =============================================================================================
// `koopinv report` and `run`'s report options, on the short paper-nominal study.

/// A temporary folder with one stored paper-nominal run.
struct NominalRun {
  QTemporaryDir dir;
  QString db;
  std::int64_t id = -1;
  NominalRun() {
    db = dir.filePath(QStringLiteral("F.sqlite"));
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), db,
                                             QStringLiteral("--no-report"), QStringLiteral("--json")});
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
    EXPECT_EQ(ids.size(), 1u);
    if (!ids.empty()) id = ids.front();
  }
  Outcome report(const QString& out, const QStringList& more = {}) const {
    return koopinvIn(dir.path(), QStringList{QStringLiteral("report"), QString::number(id), QStringLiteral("--db"), db,
                                           QStringLiteral("--out"), out} + more);
  }
  QString folder(const QString& out) const { return dir.filePath(out + QStringLiteral("/paper-nominal-%1").arg(id)); }
};

TEST(ReportCommand, FormatChoosesTheFiles) {
  const NominalRun run;
  ASSERT_GT(run.id, 0);
  const Outcome pdf = run.report(QStringLiteral("P"), {QStringLiteral("--format"), QStringLiteral("pdf")});
  const Outcome png = run.report(QStringLiteral("G"), {QStringLiteral("--format"), QStringLiteral("png")});
  const Outcome all = run.report(QStringLiteral("A"), {QStringLiteral("--format"), QStringLiteral("all")});
  const Outcome byDefault = run.report(QStringLiteral("D"));
  for (const Outcome* o : {&pdf, &png, &all, &byDefault}) ASSERT_EQ(o->exitCode, 0) << o->err.toStdString();

  const QStringList pdfFiles = filesIn(run.folder(QStringLiteral("P")));
  const QStringList pngFiles = filesIn(run.folder(QStringLiteral("G")));
  const QStringList allFiles = filesIn(run.folder(QStringLiteral("A")));
  ASSERT_FALSE(pdfFiles.isEmpty());
  ASSERT_FALSE(pngFiles.isEmpty());
  EXPECT_TRUE(pdfFiles.contains(QStringLiteral("report.pdf")));
  EXPECT_FALSE(pngFiles.contains(QStringLiteral("report.pdf")));
  // Besides the format asked for, only each figure's sidecar <figure>.json (reports/report.h).
  const auto only = [](const QStringList& names, const QString& suffix) {
    QStringList kept;
    for (const QString& name : names)
      if (name.endsWith(suffix)) kept << name;
    return kept;
  };
  EXPECT_EQ(only(pdfFiles, QStringLiteral(".pdf")).size() + only(pdfFiles, QStringLiteral(".json")).size(), pdfFiles.size()) << pdfFiles.join(' ').toStdString();
  EXPECT_EQ(only(pngFiles, QStringLiteral(".png")).size() + only(pngFiles, QStringLiteral(".json")).size(), pngFiles.size()) << pngFiles.join(' ').toStdString();
  // The same figures each way: tracking, error and identification of the one case.
  QStringList pdfStems, pngStems, sidecarStems;
  for (const FigureName& f : figureStems(pdfFiles, QStringLiteral(".pdf"))) pdfStems << f.stem;
  for (const FigureName& f : figureStems(pngFiles, QStringLiteral(".png"))) pngStems << f.stem;
  for (const FigureName& f : figureStems(allFiles, QStringLiteral(".json"))) sidecarStems << f.stem;
  EXPECT_EQ(pdfStems.size(), only(pdfFiles, QStringLiteral(".pdf")).size() - 1);
  EXPECT_EQ(pngStems, pdfStems);
  EXPECT_EQ(sidecarStems, pdfStems);
  EXPECT_GE(pngStems.size(), 3);
  std::set<QString> both(pdfFiles.begin(), pdfFiles.end());
  both.insert(pngFiles.begin(), pngFiles.end());
  EXPECT_EQ(std::set<QString>(allFiles.begin(), allFiles.end()), both);
  EXPECT_EQ(filesIn(run.folder(QStringLiteral("D"))), allFiles) << "the default format is all";
  // Each format writes the same bytes as `all`.
  for (const QString& name : pdfFiles)
    EXPECT_TRUE(readFile(QDir(run.folder(QStringLiteral("P"))).filePath(name)) == readFile(QDir(run.folder(QStringLiteral("A"))).filePath(name))) << name.toStdString();
  for (const QString& name : pngFiles)
    EXPECT_TRUE(readFile(QDir(run.folder(QStringLiteral("G"))).filePath(name)) == readFile(QDir(run.folder(QStringLiteral("A"))).filePath(name))) << name.toStdString();

  // stdout names the main file: report.pdf, or the folder when there is none.
  EXPECT_EQ(pdf.out.trimmed(), QStringLiteral("P/paper-nominal-%1/report.pdf").arg(run.id).toUtf8());
  EXPECT_EQ(all.out.trimmed(), QStringLiteral("A/paper-nominal-%1/report.pdf").arg(run.id).toUtf8());
  EXPECT_EQ(png.out.trimmed(), QStringLiteral("G/paper-nominal-%1").arg(run.id).toUtf8());
}

TEST(ReportCommand, BadFormatAndUnknownRunsAreRefused) {
  const NominalRun run;
  ASSERT_GT(run.id, 0);
  const QStringList before = entriesIn(run.dir.path());

  const Outcome bad = run.report(QStringLiteral("X"), {QStringLiteral("--format"), QStringLiteral("x")});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(bad.err.contains("--format: expected pdf, png or all, got 'x'")) << bad.err.toStdString();
  const Outcome upper = run.report(QStringLiteral("X"), {QStringLiteral("--format"), QStringLiteral("PDF")});
  EXPECT_EQ(upper.exitCode, 2);
  EXPECT_TRUE(upper.err.contains("--format: expected pdf, png or all, got 'PDF'")) << upper.err.toStdString();

  const Outcome unknown = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("999"), QStringLiteral("--db"), run.db,
                                                   QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(unknown.err.contains("999")) << "the message names the id: " << unknown.err.toStdString();
  // One unknown id among known ones refuses the whole report.
  const Outcome mixed = koopinvIn(run.dir.path(), {QStringLiteral("report"), QString::number(run.id), QStringLiteral("998"),
                                                 QStringLiteral("--db"), run.db, QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(mixed.exitCode, 2);
  EXPECT_TRUE(mixed.err.contains("998")) << mixed.err.toStdString();

  const Outcome none = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("--db"), run.db, QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(none.exitCode, 2);
  EXPECT_TRUE(none.err.contains("expected one or more run ids")) << none.err.toStdString();
  const Outcome word = koopinvIn(run.dir.path(), {QStringLiteral("report"), QStringLiteral("one"), QStringLiteral("--db"), run.db,
                                                QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(word.exitCode, 2);
  const Outcome noDatabase = koopinvIn(run.dir.path(), {QStringLiteral("report"), QString::number(run.id), QStringLiteral("--db"),
                                                      run.dir.filePath(QStringLiteral("missing.sqlite")), QStringLiteral("--out"), QStringLiteral("X")});
  EXPECT_EQ(noDatabase.exitCode, 2) << noDatabase.err.toStdString();
  // Nothing was written: no report folder, no database created.
  EXPECT_EQ(entriesIn(run.dir.path()), before);
}

TEST(RunReportOptions, NoReportAndNoStoreWriteNoReport) {
  {
    // --no-report: the run is stored, no report folder appears (default --out is koopinv-out).
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"),
                                             QStringLiteral("F.sqlite"), QStringLiteral("--no-report")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_FALSE(run.err.contains("report:")) << run.err.toStdString();
    const QStringList entries = entriesIn(dir.path());
    EXPECT_TRUE(entries.contains(QStringLiteral("F.sqlite")));
    for (const QString& entry : entries) EXPECT_FALSE(QFileInfo(dir.filePath(entry)).isDir()) << "a folder appeared: " << entry.toStdString();
  }
  {
    // Without --out the report goes to koopinv-out/ in the working directory.
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), QStringLiteral("F.sqlite")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("koopinv: report: koopinv-out/paper-nominal-1/report.pdf")) << run.err.toStdString();
    EXPECT_TRUE(QFileInfo(dir.filePath(QStringLiteral("koopinv-out/paper-nominal-1/report.pdf"))).isFile());
  }
  {
    // --no-store: neither database (not even $KOOPINV_DB) nor report: the folder stays empty.
    QTemporaryDir dir;
    const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-store")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_EQ(entriesIn(dir.path()), QStringList{});
    EXPECT_FALSE(run.err.contains("report:")) << run.err.toStdString();
  }
  {
    // --out with --no-report or --no-store is a contradiction: exit 2 before anything is done.
    QTemporaryDir dir;
    const Outcome noReport = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), QStringLiteral("F.sqlite"),
                                                  QStringLiteral("--out"), QStringLiteral("X"), QStringLiteral("--no-report")});
    EXPECT_EQ(noReport.exitCode, 2);
    EXPECT_TRUE(noReport.err.contains("--out")) << noReport.err.toStdString();
    EXPECT_TRUE(noReport.err.contains("--no-report")) << noReport.err.toStdString();
    const Outcome noStore = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--out"),
                                                 QStringLiteral("X"), QStringLiteral("--no-store")});
    EXPECT_EQ(noStore.exitCode, 2);
    EXPECT_TRUE(noStore.err.contains("--out")) << noStore.err.toStdString();
    EXPECT_EQ(entriesIn(dir.path()), QStringList{}) << "nothing is stored or rendered for refused options";
  }
}

}  // namespace
}  // namespace koopinv::testing::report_cli
