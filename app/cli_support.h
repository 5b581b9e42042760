// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What every command of the command line shares: output, usage errors, option parsing and the
/// choice of the run database.

#include <chrono>
#include <cstdint>

#include <QCommandLineParser>
#include <QDateTime>
#include <QJsonObject>
#include <QString>
#include <QStringList>

namespace koopinv::app {

void writeOut(const QString& text);
void writeErr(const QString& text);
void writeJson(const QJsonObject& object);

/// An invalid command line: exit code 2 with the message.
struct UsageError {
  QString message;
};

/// Parses the options of a command; unknown options and missing values are usage errors
/// (QCommandLineParser::process() would exit 1 on them).
void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments);

/// Adds --db PATH.
void addDatabaseOption(QCommandLineParser& parser);
/// --db PATH, else the environment variable KOOPINV_DB, else koopinv.sqlite here.
QString databasePath(const QCommandLineParser& parser);

/// A clock reading as a UTC date, to the millisecond (the precision the database stores).
QDateTime utcTime(std::chrono::system_clock::time_point time);

/// A seed argument: a non-negative integer up to 2^63 - 1; `option` names it in the message.
std::uint64_t parseSeed(const QString& text, const QString& option);

/// The bytes of the file at `path`; a file that cannot be read is an InputError naming it.
QByteArray readWholeFile(const QString& path);

/// Writes `bytes` to `path` whole or not at all (QSaveFile); a failure is an InputError on
/// `field` (the option that named the path, or empty) naming the path and the reason.
void writeWholeFile(const QString& path, const QByteArray& bytes, const QString& field);

/// A positive integer argument such as a run id; `what` names it in the message.
std::int64_t positiveInteger(const QString& text, const QString& what);

}  // namespace koopinv::app
