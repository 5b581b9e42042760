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

#include "common/errors.h"

namespace koopinv::app {

void writeOut(const QString& text);
void writeErr(const QString& text);
void writeJson(const QJsonObject& object);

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

/// A positive integer argument such as a run id; `what` names it in the message.
std::int64_t positiveInteger(const QString& text, const QString& what);

}  // namespace koopinv::app
