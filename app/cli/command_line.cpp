// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/command_line.h"

#include <cstdio>

#include <limits>

#include <QJsonDocument>


namespace koopinv::app {

void writeOut(const QString& text) {
  const QByteArray bytes = text.toUtf8();
  std::fwrite(bytes.constData(), 1, static_cast<std::size_t>(bytes.size()), stdout);
  std::fflush(stdout);
}

void writeErr(const QString& text) {
  const QByteArray bytes = text.toUtf8();
  std::fwrite(bytes.constData(), 1, static_cast<std::size_t>(bytes.size()), stderr);
}

void writeJson(const QJsonObject& object) {
  writeOut(QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Indented)));
}

void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments) {
  parser.setOptionsAfterPositionalArgumentsMode(QCommandLineParser::ParseAsOptions);
  if (!parser.parse(arguments)) throw UsageError{parser.errorText()};
}

bool parseOrHelp(QCommandLineParser& parser, const QStringList& arguments, const QString& usage) {
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (!parser.isSet(QStringLiteral("help"))) return false;
  writeOut(usage);
  return true;
}

QStringList parseSubcommand(QCommandLineParser& parser, const QStringList& arguments) {
  addDatabaseOption(parser);
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  return parser.positionalArguments().mid(1);
}

QString commandLine(const QString& command, const QStringList& arguments) {
  return (QStringList{QStringLiteral("koopinv"), command} + arguments.mid(1)).join(QLatin1Char(' '));
}

void addDatabaseOption(QCommandLineParser& parser) {
  parser.addOption({QStringLiteral("db"), QStringLiteral("the run database"), QStringLiteral("PATH")});
}

QString databasePath(const QCommandLineParser& parser) {
  if (parser.isSet(QStringLiteral("db"))) {
    const QString path = parser.value(QStringLiteral("db"));
    if (path.isEmpty()) throw UsageError{QStringLiteral("--db: expected a file path, got ''")};
    return path;
  }
  const QString fromEnvironment = qEnvironmentVariable("KOOPINV_DB");
  return fromEnvironment.isEmpty() ? QStringLiteral("koopinv.sqlite") : fromEnvironment;
}

std::uint64_t parseSeed(const QString& text, const QString& option) {
  bool ok = false;
  const qulonglong value = text.toULongLong(&ok);
  if (!ok || value > static_cast<qulonglong>(std::numeric_limits<qint64>::max()))
    throw UsageError{QStringLiteral("%1: expected a non-negative integer, got '%2'").arg(option, text)};
  return value;
}

std::int64_t positiveInteger(const QString& text, const QString& what) {
  bool ok = false;
  const qlonglong value = text.toLongLong(&ok);
  if (!ok || value < 1) throw UsageError{QStringLiteral("%1: expected a positive integer, got '%2'").arg(what, text)};
  return value;
}

}  // namespace koopinv::app
