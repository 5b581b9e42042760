// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The run database end to end, as the tests of `koopinv run`, `runs` and `db` drive it: the
/// real koopinv binary storing into, browsing and checking a real database file in a temporary
/// directory of each test (the RunsCli fixture), in an environment whose KOOPINV_DB and working
/// directory lie in a temporary directory of the test process. Needs KOOPINV_BINARY defined.

#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/files.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

namespace koopinv::testing::runs_cli {

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// Whether `koopinv run` renders a report after storing. These tests are about the database:
/// they turn reports off (--no-report) where the binary has them, to keep the runs fast.
inline bool runRendersReports() {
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
inline std::unique_ptr<QProcess> newProcess(QStringList arguments) {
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

inline Outcome finish(QProcess& process) {
  EXPECT_TRUE(process.waitForFinished(120000)) << process.arguments().join(' ').toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
          process.readAllStandardError()};
}

/// Runs koopinv to the end; `setUp` may change the environment and working directory first.
inline Outcome koopinv(const QStringList& arguments, const std::function<void(QProcess&)>& setUp = {}) {
  const std::unique_ptr<QProcess> process = newProcess(arguments);
  if (setUp) setUp(*process);
  process->start();
  return finish(*process);
}

using Places = std::map<QString, QString>;

/// `text` with each placeholder {name} replaced by its place.
inline QString fill(QString text, const Places& places) {
  for (const auto& [name, value] : places) text.replace(QLatin1Char('{') + name + QLatin1Char('}'), value);
  return text;
}

/// "runs show 1 --db {db}" as arguments: split at spaces, placeholders filled.
inline QStringList words(const QString& text, const Places& places = {}) {
  QStringList result = text.split(QLatin1Char(' '), Qt::SkipEmptyParts);
  for (QString& word : result) word = fill(word, places);
  return result;
}

inline QJsonObject parseObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << ": " << bytes.left(200).toStdString();
  return document.object();
}

inline std::vector<std::int64_t> runIds(const QJsonArray& runs) {
  std::vector<std::int64_t> ids;
  for (const QJsonValue& run : runs) ids.push_back(run[QStringLiteral("run_id")].toInteger(-1));
  return ids;
}

inline bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

inline constexpr const char* kSeries[] = {"t", "y_d", "u", "y", "y_clean"};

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
    EXPECT_EQ(result[QStringLiteral("schema_version")].toInt(), 4);  // the current schema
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

}  // namespace koopinv::testing::runs_cli
