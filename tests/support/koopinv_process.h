// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The real koopinv binary as an end-to-end test runs it: in a working directory of the test's
/// own, on a machine without a display (no DISPLAY, WAYLAND_DISPLAY or QT_QPA_PLATFORM: koopinv
/// must choose the offscreen platform itself), with KOOPINV_DB inside that directory so that a
/// command without --db never reaches a database outside it. koopinvIn needs KOOPINV_BINARY
/// defined (the end-to-end tests); runProgram and jsonObject serve any test.

#include <map>

#include <gtest/gtest.h>
#include <QByteArray>
#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QString>
#include <QStringList>

namespace koopinv::testing {

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// Runs `program` to the end in `workingDirectory`.
inline Outcome runProgram(const QString& program, const QStringList& arguments, const QString& workingDirectory,
                          const QProcessEnvironment& environment = QProcessEnvironment::systemEnvironment()) {
  QProcess process;
  process.setProcessEnvironment(environment);
  process.setWorkingDirectory(workingDirectory);
  process.start(program, arguments);
  EXPECT_TRUE(process.waitForStarted(10000)) << program.toStdString() << ": " << process.errorString().toStdString();
  EXPECT_TRUE(process.waitForFinished(300000)) << program.toStdString() << ' ' << arguments.join(' ').toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
          process.readAllStandardError()};
}

#ifdef KOOPINV_BINARY
/// koopinv ARGUMENTS in `dir` (see the file comment); `more` adds environment variables.
inline Outcome koopinvIn(const QString& dir, const QStringList& arguments, const std::map<QString, QString>& more = {}) {
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) environment.remove(QString::fromLatin1(name));
  environment.insert(QStringLiteral("KOOPINV_DB"), QDir(dir).filePath(QStringLiteral("default.sqlite")));
  for (const auto& [name, value] : more) environment.insert(name, value);
  return runProgram(QStringLiteral(KOOPINV_BINARY), arguments, dir, environment);
}
#endif

/// The JSON object of `bytes`, failing the test when it is not one.
inline QJsonObject jsonObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << "\n" << bytes.left(400).toStdString();
  return document.object();
}

}  // namespace koopinv::testing
