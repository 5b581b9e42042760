// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv db check: the run database's integrity, foreign keys and schema version.

#include <QCommandLineParser>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/store/run_database.h"

namespace koopinv::app {

int dbCommand(const QStringList& arguments) {
  const QString sub = arguments.value(1);
  if (sub != QStringLiteral("check"))
    throw UsageError{QStringLiteral("db: expected 'check', got '%1'").arg(sub)};
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (!rest.isEmpty()) throw UsageError{QStringLiteral("db check: expected no argument, got '%1'").arg(rest.join(QLatin1Char(' ')))};
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  const DatabaseCheck check = db.check();
  if (parser.isSet(QStringLiteral("json"))) {
    writeJson(QJsonObject{{QStringLiteral("path"), db.path()},
                          {QStringLiteral("integrity"), check.integrity},
                          {QStringLiteral("schema_version"), check.schemaVersion},
                          {QStringLiteral("runs"), static_cast<qint64>(check.runs)},
                          {QStringLiteral("cases"), static_cast<qint64>(check.cases)}});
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

}  // namespace koopinv::app
