// SPDX-License-Identifier: GPL-3.0-or-later
// Start-up: the commands that draw nothing load none of the drawing libraries (the dynamic
// loader's own record, LD_DEBUG=files, lists every object it maps); the commands that draw load
// the drawing module; a missing module is a clear error; an installed tree draws.
#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"

namespace {

using koopinv::testing::Outcome;

/// The libraries of the drawing module, by the names the loader prints.
const QStringList kDrawingLibraries{QStringLiteral("libkoopinv-render.so"), QStringLiteral("libOSMesa"),
                                    QStringLiteral("libpoppler"),           QStringLiteral("libQt6Gui"),
                                    QStringLiteral("libQt6Widgets"),        QStringLiteral("libQt6PrintSupport"),
                                    QStringLiteral("libQCustomPlot"),       QStringLiteral("libLLVM")};

struct Traced {
  Outcome outcome;
  QByteArray loaded;  ///< the loader's record: every object it mapped, and why
};

/// `program ARGUMENTS` in `dir`, its loader's record written by LD_DEBUG_OUTPUT beside it.
Traced traced(const QString& program, const QString& dir, const QStringList& arguments) {
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) environment.remove(QString::fromLatin1(name));
  environment.insert(QStringLiteral("KOOPINV_DB"), QDir(dir).filePath(QStringLiteral("default.sqlite")));
  const QString record = QDir(dir).filePath(QStringLiteral("ld-debug"));
  environment.insert(QStringLiteral("LD_DEBUG"), QStringLiteral("files"));
  environment.insert(QStringLiteral("LD_DEBUG_OUTPUT"), record);
  Traced result{koopinv::testing::runProgram(program, arguments, dir, environment), {}};
  // The loader appends the process id: ld-debug.<pid>, one file per process.
  for (const QFileInfo& file : QDir(dir).entryInfoList({QStringLiteral("ld-debug.*")}, QDir::Files)) {
    QFile f(file.filePath());
    EXPECT_TRUE(f.open(QIODevice::ReadOnly));
    result.loaded += f.readAll();
    f.close();
    f.remove();
  }
  EXPECT_FALSE(result.loaded.isEmpty()) << "LD_DEBUG wrote nothing";
  return result;
}

QStringList drawingLibrariesIn(const QByteArray& loaded) {
  QStringList found;
  for (const QString& library : kDrawingLibraries)
    if (loaded.contains(library.toLatin1())) found << library;
  return found;
}

TEST(Startup, CommandsThatDrawNothingLoadNoDrawingLibrary) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QList<QStringList> commands{
      {QStringLiteral("--version")},
      {QStringLiteral("--help")},
      {QStringLiteral("studies")},
      {QStringLiteral("compare"), QStringLiteral("--help")},
      {QStringLiteral("report"), QStringLiteral("--help")},
      {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--check")},
      {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-report")},
      {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-store")},
      {QStringLiteral("runs"), QStringLiteral("list")},  // of the run just stored
      {QStringLiteral("runs"), QStringLiteral("show"), QStringLiteral("1")},
  };
  for (const QStringList& command : commands) {
    const Traced run = traced(QStringLiteral(KOOPINV_BINARY), dir.path(), command);
    EXPECT_EQ(run.outcome.exitCode, 0) << command.join(' ').toStdString() << "\n" << run.outcome.err.toStdString();
    EXPECT_EQ(drawingLibrariesIn(run.loaded), QStringList{}) << command.join(' ').toStdString();
  }
}

TEST(Startup, CommandsThatDrawLoadTheDrawingModule) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const Traced run = traced(QStringLiteral(KOOPINV_BINARY), dir.path(),
                            {QStringLiteral("run"), QStringLiteral("paper-nominal")});
  ASSERT_EQ(run.outcome.exitCode, 0) << run.outcome.err.toStdString();
  // The same record that shows them absent above shows them here: the check can fail.
  for (const QString& library : {QStringLiteral("libkoopinv-render.so"), QStringLiteral("libQt6Widgets"), QStringLiteral("libQCustomPlot")})
    EXPECT_TRUE(run.loaded.contains(library.toLatin1())) << library.toStdString();
  EXPECT_TRUE(run.loaded.contains("dynamically loaded by")) << "the module is loaded on first use, not linked";
  // OSMesa (with LLVM) only where a surface is drawn, and this report has none.
  EXPECT_FALSE(run.loaded.contains("libOSMesa"));
}

/// A report with the N x dt surface loads OSMesa, on first use, from the drawing module.
TEST(Startup, TheSurfaceLoadsOsmesaWhenItIsDrawn) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const Outcome shown = koopinv::testing::koopinvIn(dir.path(), {QStringLiteral("studies"), QStringLiteral("show"), QStringLiteral("paper-sweep")});
  ASSERT_EQ(shown.exitCode, 0);
  QJsonObject study = koopinv::testing::jsonObject(shown.out);
  study[QStringLiteral("name")] = QStringLiteral("small-sweep");
  study[QStringLiteral("sweep")] = QJsonObject{{QStringLiteral("operator.N"), QJsonArray{2, 4, 6}},
                                               {QStringLiteral("operator.dt"), QJsonArray{0.5, 1.0}}};
  study[QStringLiteral("store_series")] = QJsonArray{QStringLiteral("N=4 dt=0.5")};
  const QString path = dir.filePath(QStringLiteral("small-sweep.json"));
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(QJsonDocument(study).toJson());
  file.close();
  const Traced run = traced(QStringLiteral(KOOPINV_BINARY), dir.path(), {QStringLiteral("run"), path});
  ASSERT_EQ(run.outcome.exitCode, 0) << run.outcome.err.toStdString();
  EXPECT_TRUE(QFileInfo::exists(dir.filePath(QStringLiteral("koopinv-out/small-sweep-1/fig2-surface.png")))) << run.outcome.err.toStdString();
  EXPECT_TRUE(run.loaded.contains("libOSMesa")) << "no surface drawn without OSMesa";
}

/// A copy of the binary without its lib/koopinv folder still runs what draws nothing, and says
/// what is missing where it draws.
TEST(Startup, AMissingDrawingModuleIsAClearError) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  ASSERT_TRUE(QDir(dir.path()).mkpath(QStringLiteral("tree/bin")));
  const QString copy = dir.filePath(QStringLiteral("tree/bin/koopinv"));
  ASSERT_TRUE(QFile::copy(QStringLiteral(KOOPINV_BINARY), copy));
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.remove(QStringLiteral("LD_LIBRARY_PATH"));
  environment.insert(QStringLiteral("KOOPINV_DB"), dir.filePath(QStringLiteral("default.sqlite")));
  const Outcome version = koopinv::testing::runProgram(copy, {QStringLiteral("--version")}, dir.path(), environment);
  EXPECT_EQ(version.exitCode, 0) << version.err.toStdString();
  const Outcome stored = koopinv::testing::runProgram(
      copy, {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--no-report")}, dir.path(), environment);
  ASSERT_EQ(stored.exitCode, 0) << stored.err.toStdString();
  for (const QStringList& command : {QStringList{QStringLiteral("report"), QStringLiteral("1")},
                                     QStringList{QStringLiteral("run"), QStringLiteral("paper-nominal")},
                                     QStringList{QStringLiteral("compare"), dir.path(), dir.path(), QStringLiteral("--out"),
                                                 dir.filePath(QStringLiteral("cmp"))}}) {
    const Outcome drawn = koopinv::testing::runProgram(copy, command, dir.path(), environment);
    EXPECT_EQ(drawn.exitCode, 2) << command.join(' ').toStdString();
    // Where the binary's RUNPATH points, $ORIGIN/../lib/koopinv, named in full.
    const QString expected = QDir::cleanPath(QFileInfo(copy).canonicalPath() + QStringLiteral("/../lib/koopinv/libkoopinv-render.so"));
    EXPECT_TRUE(drawn.err.contains(expected.toUtf8())) << drawn.err.toStdString();
    EXPECT_TRUE(drawn.err.contains("drawing module")) << drawn.err.toStdString();
  }
}

/// `cmake --install` into a prefix: bin/koopinv finds lib/koopinv/libkoopinv-render.so through its
/// RUNPATH, and the report of a run is drawn.
TEST(Startup, AnInstalledTreeDrawsItsReports) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString prefix = dir.filePath(QStringLiteral("prefix"));
  const Outcome installed = koopinv::testing::runProgram(
      QStringLiteral(KOOPINV_CMAKE_COMMAND),
      {QStringLiteral("--install"), QStringLiteral(KOOPINV_BUILD_DIR), QStringLiteral("--prefix"), prefix}, dir.path());
  ASSERT_EQ(installed.exitCode, 0) << installed.out.toStdString() << installed.err.toStdString();
  ASSERT_TRUE(QFileInfo::exists(prefix + QStringLiteral("/lib/koopinv/libkoopinv-render.so")));
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.remove(QStringLiteral("LD_LIBRARY_PATH"));
  environment.insert(QStringLiteral("KOOPINV_DB"), dir.filePath(QStringLiteral("default.sqlite")));
  const Outcome run = koopinv::testing::runProgram(
      prefix + QStringLiteral("/bin/koopinv"),
      {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--out"), dir.filePath(QStringLiteral("out"))},
      dir.path(), environment);
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  EXPECT_FALSE(QDir(dir.filePath(QStringLiteral("out"))).entryList({QStringLiteral("*")}, QDir::Dirs | QDir::NoDotAndDotDot).isEmpty());
}

}  // namespace
