// SPDX-License-Identifier: GPL-3.0-or-later
// Report folders end to end (app/report/report_folder.h): --out checked before any run is
// computed or stored (a path under /proc, a file, a folder the user cannot write, tried as the
// user nobody since root ignores permission bits), a report folder that exists kept and the new
// report put beside it (~2, ~3), --force replacing it whole, and no hidden staging folder left.

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>

#include <unistd.h>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {
namespace {

QStringList words(const QString& line) { return line.split(QLatin1Char(' '), Qt::SkipEmptyParts); }

QStringList entries(const QString& dir) {
  return QDir(dir).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot, QDir::Name);
}

QByteArray bytesOf(const QString& path) {
  QFile file(path);
  return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

TEST(ReportFolder, AnOutThatCannotHoldAReportIsRefusedBeforeAnyRunIsStored) {
  const QTemporaryDir dir;
  QFile file(dir.filePath(QStringLiteral("afile")));
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.close();
  const struct {
    QString out, message;
  } cases[] = {
      {QStringLiteral("/proc/koopinv/out"),
       QStringLiteral("koopinv: error: --out: cannot write a report under '/proc/koopinv/out': No such file or directory (in '/proc')\n")},
      {QStringLiteral("afile"),
       QStringLiteral("koopinv: error: --out: 'afile' is a file, not a folder (expected a folder to write the report folder into)\n")},
      {QStringLiteral("afile/sub"), QStringLiteral("koopinv: error: --out: 'afile/sub' cannot be created: '%1' is a file, not a folder\n")
                                        .arg(QFileInfo(dir.filePath(QStringLiteral("afile"))).absoluteFilePath())},
  };
  for (const auto& c : cases) {
    const Outcome run = koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --db runs.sqlite --out ") + c.out));
    EXPECT_EQ(run.exitCode, 2) << c.out.toStdString();
    EXPECT_EQ(QString::fromUtf8(run.err), c.message);
    EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("runs.sqlite")))) << "nothing stored for " << c.out.toStdString();
  }
  EXPECT_EQ(entries(dir.path()), QStringList{QStringLiteral("afile")});
}

TEST(ReportFolder, AFolderTheUserCannotWriteIsRefusedWithTheSystemsReason) {
  if (geteuid() != 0) GTEST_SKIP() << "drops privileges with setpriv, which needs root";
  if (!QFileInfo::exists(QStringLiteral("/usr/bin/setpriv"))) GTEST_SKIP() << "no setpriv";
  const QStringList asNobody{QStringLiteral("--reuid=nobody"), QStringLiteral("--regid=nogroup"), QStringLiteral("--clear-groups"),
                             QStringLiteral(KOOPINV_BINARY)};
  // A drawing command loads the drawing module first: nobody must be able to reach both (a build
  // folder of mode 700, or a binary nobody may not read, whose /proc/self/exe it cannot follow).
  const Outcome probe = runProgram(QStringLiteral("/usr/bin/setpriv"),
                                   asNobody + words(QStringLiteral("report 1 --db /nonexistent/none.sqlite")), QDir::tempPath());
  if (probe.exitCode != 2 || probe.err.contains("drawing module"))
    GTEST_SKIP() << "the user nobody cannot run " << KOOPINV_BINARY << " with its drawing module: " << probe.err.toStdString();
  const QTemporaryDir dir;
  ASSERT_TRUE(QFile::setPermissions(dir.path(), QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner |
                                                     QFileDevice::ReadOther | QFileDevice::WriteOther | QFileDevice::ExeOther));
  const QString locked = dir.filePath(QStringLiteral("locked"));
  ASSERT_TRUE(QDir().mkpath(locked));
  ASSERT_TRUE(QFile::setPermissions(locked, QFileDevice::ReadOwner | QFileDevice::ExeOwner | QFileDevice::ReadOther | QFileDevice::ExeOther));
  const Outcome run = runProgram(QStringLiteral("/usr/bin/setpriv"), asNobody + words(QStringLiteral("run paper-nominal --db runs.sqlite --out locked")),
                                 dir.path());
  EXPECT_EQ(run.exitCode, 2) << run.err.toStdString();
  EXPECT_EQ(QString::fromUtf8(run.err),
            QStringLiteral("koopinv: error: --out: cannot write a report under 'locked': Permission denied (in '%1')\n").arg(locked));
  EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("runs.sqlite"))));
  EXPECT_TRUE(entries(locked).isEmpty());
}

TEST(ReportFolder, AnExistingReportIsKeptTheNewOneGoesBesideItAndForceReplacesItWhole) {
  const QTemporaryDir dir;
  // Two databases, each with its run 1: the same folder name, paper-nominal-1.
  const Outcome first = koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --db a.sqlite --out o")));
  ASSERT_EQ(first.exitCode, 0) << first.err.toStdString();
  EXPECT_TRUE(first.err.contains("koopinv: report: o/paper-nominal-1/report.pdf\n")) << first.err.toStdString();
  const QString kept = dir.filePath(QStringLiteral("o/paper-nominal-1/report.pdf"));
  const QByteArray before = bytesOf(kept);
  ASSERT_FALSE(before.isEmpty());
  QFile stray(dir.filePath(QStringLiteral("o/paper-nominal-1/notes.txt")));
  ASSERT_TRUE(stray.open(QIODevice::WriteOnly));
  stray.write("mine\n");
  stray.close();

  const Outcome second = koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --db b.sqlite --out o")));
  ASSERT_EQ(second.exitCode, 0) << second.err.toStdString();
  EXPECT_TRUE(second.err.contains("koopinv: report: o/paper-nominal-1~2/report.pdf\n")) << second.err.toStdString();
  const Outcome third = koopinvIn(dir.path(), words(QStringLiteral("report 1 --db b.sqlite --out o")));
  ASSERT_EQ(third.exitCode, 0) << third.err.toStdString();
  EXPECT_EQ(third.out, "o/paper-nominal-1~3/report.pdf\n");
  EXPECT_EQ(entries(dir.filePath(QStringLiteral("o"))),
            (QStringList{QStringLiteral("paper-nominal-1"), QStringLiteral("paper-nominal-1~2"), QStringLiteral("paper-nominal-1~3")}));
  EXPECT_EQ(bytesOf(kept), before);  // untouched
  EXPECT_TRUE(QFileInfo::exists(dir.filePath(QStringLiteral("o/paper-nominal-1/notes.txt"))));

  // --force: the folder replaced whole (the file of mine in it is gone), nothing else touched,
  // and no hidden folder left beside it.
  const Outcome forced = koopinvIn(dir.path(), words(QStringLiteral("report 1 --db b.sqlite --out o --force")));
  ASSERT_EQ(forced.exitCode, 0) << forced.err.toStdString();
  EXPECT_EQ(forced.out, "o/paper-nominal-1/report.pdf\n");
  EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("o/paper-nominal-1/notes.txt"))));
  EXPECT_TRUE(QFileInfo(kept).isFile());
  EXPECT_EQ(entries(dir.filePath(QStringLiteral("o/paper-nominal-1"))), entries(dir.filePath(QStringLiteral("o/paper-nominal-1~2"))));
  EXPECT_EQ(entries(dir.filePath(QStringLiteral("o"))),
            (QStringList{QStringLiteral("paper-nominal-1"), QStringLiteral("paper-nominal-1~2"), QStringLiteral("paper-nominal-1~3")}));

  const Outcome misuse = koopinvIn(dir.path(), words(QStringLiteral("run paper-nominal --no-report --force --db c.sqlite")));
  EXPECT_EQ(misuse.exitCode, 2);
  EXPECT_TRUE(misuse.err.contains("--force: no report is rendered with --no-report, --no-store or --shard")) << misuse.err.toStdString();
}

}  // namespace
}  // namespace koopinv::testing
