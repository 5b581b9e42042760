// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file command_line.h
/// What every command of the command line shares: output on stdout and stderr, option parsing
/// (with --help), the choice of the run database, seeds and ids read from options. Rejected
/// options are UsageErrors (common/errors.h).

#include <cstdint>

#include <QCommandLineParser>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "common/errors.h"

namespace koopinv::app {

void writeOut(const QString& text);
void writeErr(const QString& text);
void writeJson(const QJsonObject& object);

/// Parses the options of a command; unknown options and missing values are usage errors
/// (QCommandLineParser::process() would exit 1 on them). An unknown option is named as typed,
/// with the closest known option when one is close: `unknown option '--no-stor'; did you mean
/// '--no-store'?`.
void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments);

/// Adds -h/--help, parses the command's options (parseOrThrow) and, when help was asked for,
/// writes `usage` to stdout: returns whether it did, and the command then ends with success.
bool parseOrHelp(QCommandLineParser& parser, const QStringList& arguments, const QString& usage);

/// Parses the options of a sub-command (runs list, db check, ...) with --db PATH and --help
/// added; returns the positional arguments after the sub-command's name.
QStringList parseSubcommand(QCommandLineParser& parser, const QStringList& arguments);

/// "koopinv <command> <arguments...>": the command line that made a run, as it records it.
QString commandLine(const QString& command, const QStringList& arguments);

/// Adds --db PATH.
void addDatabaseOption(QCommandLineParser& parser);
/// --db PATH, else the environment variable KOOPINV_DB, else koopinv.sqlite here.
QString databasePath(const QCommandLineParser& parser);

/// A seed argument: a non-negative integer up to 2^63 - 1; `option` names it in the message.
std::uint64_t parseSeed(const QString& text, const QString& option);

/// A positive integer argument such as a run id; `what` names it in the message.
std::int64_t positiveInteger(const QString& text, const QString& what);

}  // namespace koopinv::app
