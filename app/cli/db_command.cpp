// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv db: the run database's integrity, foreign keys and schema version (check), and the
// parts of a sharded study assembled into complete runs (merge, app/store/shard_merge.h).

#include <QCommandLineParser>
#include <QJsonArray>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "common/suggestion.h"
#include "app/store/run_database.h"
#include "app/store/shard_merge.h"

namespace koopinv::app {
namespace {

const QString kDbUsage = QStringLiteral(
    "Usage: koopinv db check [--db PATH] [--json]\n"
    "       koopinv db merge OUT.sqlite SHARD.sqlite... [--json]\n"
    "\n"
    "check  SQLite's integrity check, the foreign keys, the schema version and the counts of\n"
    "       a run database (--db PATH, default: $KOOPINV_DB, else koopinv.sqlite here) or of\n"
    "       a shard file\n"
    "merge  the parts that 'koopinv run STUDY --shard I/N --db SHARD.sqlite' stored in each\n"
    "       shard file, assembled into complete runs stored in OUT (new, or a database of\n"
    "       complete runs), all in one transaction: every run of every (study, seed) needs the\n"
    "       parts of all its cases, each exactly once, from one study document, one code\n"
    "       version and one split I/N; otherwise nothing is merged and the exit code is 2\n");

int checkCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kDbUsage);
    return kSuccess;
  }
  if (!rest.isEmpty()) throw UsageError{QStringLiteral("db check: expected no argument, got '%1'").arg(rest.join(QLatin1Char(' ')))};
  // A shard file is checked too, and said to be one.
  RunDatabase db(databasePath(parser), RunDatabase::Access::inspect);
  const DatabaseCheck check = db.check();
  const bool shard = check.parts > 0;
  if (parser.isSet(QStringLiteral("json"))) {
    writeJson(QJsonObject{{QStringLiteral("path"), db.path()},
                          {QStringLiteral("integrity"), check.integrity},
                          {QStringLiteral("schema_version"), check.schemaVersion},
                          {QStringLiteral("kind"), shard ? QStringLiteral("shard") : QStringLiteral("runs")},
                          {QStringLiteral("runs"), static_cast<qint64>(check.runs)},
                          {QStringLiteral("parts"), static_cast<qint64>(check.parts)},
                          {QStringLiteral("cases"), static_cast<qint64>(check.cases)}});
  } else if (shard) {
    writeOut(QStringLiteral("%1: integrity %2, schema version %3, shard file: %4 part(s), %5 case(s); "
                            "assemble with koopinv db merge OUT.sqlite SHARD...\n")
                 .arg(db.path(), check.integrity)
                 .arg(check.schemaVersion)
                 .arg(check.parts)
                 .arg(check.cases));
  } else {
    writeOut(QStringLiteral("%1: integrity %2, schema version %3, %4 run(s), %5 case(s)\n")
                 .arg(db.path(), check.integrity)
                 .arg(check.schemaVersion)
                 .arg(check.runs)
                 .arg(check.cases));
  }
  if (!check.ok()) throw InputError(db.path(), QStringLiteral("the integrity check failed: %1").arg(check.integrity));
  return kSuccess;
}

int mergeCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  if (parseOrHelp(parser, arguments, kDbUsage)) return kSuccess;
  const QStringList rest = parser.positionalArguments().mid(1);
  if (rest.size() < 2)
    throw UsageError{QStringLiteral("db merge: expected OUT.sqlite and one or more shard files, got %1 argument(s)").arg(rest.size())};
  const std::vector<MergedRun> merged = mergeShards(rest.front(), rest.mid(1), commandLine(QStringLiteral("db"), arguments));
  if (parser.isSet(QStringLiteral("json"))) {
    QJsonArray runs;
    for (const MergedRun& run : merged)
      runs.append(QJsonObject{{QStringLiteral("run_id"), static_cast<qint64>(run.id)},
                              {QStringLiteral("study"), run.study},
                              {QStringLiteral("seed"), static_cast<qint64>(run.seed)},
                              {QStringLiteral("merged_from"), run.shards}});
    writeJson(QJsonObject{{QStringLiteral("path"), rest.front()}, {QStringLiteral("runs"), runs}});
    return kSuccess;
  }
  QString text;
  for (const MergedRun& run : merged)
    text += QStringLiteral("merged run %1: %2 seed %3 from %4 shards\n").arg(run.id).arg(run.study).arg(run.seed).arg(run.shards);
  writeOut(text);
  return kSuccess;
}

}  // namespace

int dbCommand(const QStringList& arguments) {
  const QString sub = arguments.value(1);
  if (sub == QStringLiteral("--help") || sub == QStringLiteral("-h") || sub.isEmpty()) {
    writeOut(kDbUsage);
    return sub.isEmpty() ? kInvalidInput : kSuccess;
  }
  if (sub == QStringLiteral("check")) return checkCommand(arguments);
  if (sub == QStringLiteral("merge")) return mergeCommand(arguments);
  const std::optional<QString> closest = closestName(sub, {QStringLiteral("check"), QStringLiteral("merge")});
  throw UsageError{QStringLiteral("db: expected 'check' or 'merge', got '%1'%2")
                       .arg(sub, closest ? QStringLiteral("; did you mean '%1'?").arg(*closest) : QString())};
}

}  // namespace koopinv::app
