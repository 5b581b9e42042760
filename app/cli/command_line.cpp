// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/command_line.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>

#include <QJsonDocument>
#include <QRegularExpression>

#include "common/suggestion.h"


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

namespace {

/// The options `parser` knows, with their dashes ("--seed", "-h"), read from the lines of Qt's
/// own help text that list them ("  -h, --help  help", "  --seed <N>  ..."): QCommandLineParser
/// lists them nowhere else.
QStringList knownOptions(const QCommandLineParser& parser) {
  static const QRegularExpression names(QStringLiteral(R"(^  (--?[A-Za-z0-9][\w-]*(?:, --?[A-Za-z0-9][\w-]*)*))"),
                                        QRegularExpression::MultilineOption);
  QStringList options;
  for (auto line = names.globalMatch(parser.helpText()); line.hasNext();)
    options += line.next().captured(1).split(QStringLiteral(", "));
  return options;
}

/// "unknown option '--fast'", with the option as it was typed and the closest known option
/// when one is close ("unknown option '--no-stor'; did you mean '--no-store'?"). Qt's own text
/// ("Unknown option 'fast'.") drops the dashes.
QString unknownOptionText(const QCommandLineParser& parser, const QStringList& arguments) {
  const QStringList unknown = parser.unknownOptionNames();
  QString typed = (unknown.front().size() > 1 ? QStringLiteral("--") : QStringLiteral("-")) + unknown.front();
  QString name = unknown.front();
  for (qsizetype i = 1; i < arguments.size(); ++i) {
    const QString& argument = arguments[i];
    if (argument == QStringLiteral("--")) break;
    if (!argument.startsWith(QLatin1Char('-')) || argument.size() < 2) continue;
    const bool isLong = argument.startsWith(QStringLiteral("--"));
    const QString word = argument.mid(isLong ? 2 : 1).section(QLatin1Char('='), 0, 0);
    // "-fast" is read as the short options f, a, s, t.
    const bool isUnknown = isLong ? unknown.contains(word)
                                  : std::any_of(word.begin(), word.end(), [&](QChar c) { return unknown.contains(QString(c)); });
    if (isUnknown) {
      typed = argument.section(QLatin1Char('='), 0, 0);
      name = word;
      break;
    }
  }
  QStringList names;  // without their dashes
  const QStringList options = knownOptions(parser);
  for (const QString& option : options) names.append(option.mid(option.startsWith(QStringLiteral("--")) ? 2 : 1));
  std::optional<QString> suggestion;
  if (const qsizetype same = names.indexOf(name); same >= 0) {
    suggestion = options[same];  // "-seed" for "--seed"
  } else if (const std::optional<QString> closest = closestName(name, names)) {
    suggestion = options[names.indexOf(*closest)];
  }
  return QStringLiteral("unknown option '%1'%2").arg(typed, suggestion ? QStringLiteral("; did you mean '%1'?").arg(*suggestion) : QString());
}

}  // namespace

void parseOrThrow(QCommandLineParser& parser, const QStringList& arguments) {
  parser.setOptionsAfterPositionalArgumentsMode(QCommandLineParser::ParseAsOptions);
  if (parser.parse(arguments)) return;
  if (!parser.unknownOptionNames().isEmpty()) throw UsageError{unknownOptionText(parser, arguments)};
  throw UsageError{parser.errorText()};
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
