// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv report: one report of stored runs, drawn from the database alone.

#include <QCommandLineParser>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/report/report_builder.h"
#include "app/report/report_folder.h"
#include "app/store/run_database.h"

namespace koopinv::app {
namespace {

const QString kReportUsage = QStringLiteral(
    "Usage: koopinv report ID... [--out DIR] [--force] [--format pdf|png|all] [--db PATH]\n"
    "\n"
    "Renders one report of the stored runs ID... from the database alone into\n"
    "DIR/<name>-<first id>/ (default DIR: koopinv-out): report.pdf and every figure as PDF\n"
    "(pdf), every figure as PNG (png), or all of them (all, the default). A folder of that\n"
    "name is kept: the report goes to <name>-<first id>~2, ~3, ... the first free name, or\n"
    "with --force replaces it whole once the new one is complete.\n");

}  // namespace

int reportCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the report folder"), QStringLiteral("DIR"), QStringLiteral("koopinv-out")});
  parser.addOption({QStringLiteral("force"), QStringLiteral("replace the report folder")});
  parser.addOption({QStringLiteral("format"), QStringLiteral("pdf, png or all"), QStringLiteral("FORMAT"), QStringLiteral("all")});
  addDatabaseOption(parser);
  if (parseOrHelp(parser, arguments, kReportUsage)) return kSuccess;
  const QString format = parser.value(QStringLiteral("format"));
  reports::FigureFormats formats = reports::FigureFormats::all;
  if (format == QStringLiteral("pdf")) {
    formats = reports::FigureFormats::pdf;
  } else if (format == QStringLiteral("png")) {
    formats = reports::FigureFormats::png;
  } else if (format != QStringLiteral("all")) {
    throw UsageError{QStringLiteral("--format: expected pdf, png or all, got '%1'").arg(format)};
  }
  const QStringList words = parser.positionalArguments();
  if (words.isEmpty()) throw UsageError{QStringLiteral("report: expected one or more run ids, got none")};
  std::vector<std::int64_t> ids;
  for (const QString& word : words) ids.push_back(positiveInteger(word, QStringLiteral("report")));
  const QString out = parser.value(QStringLiteral("out"));
  RunDatabase database(databasePath(parser), RunDatabase::Access::existing);
  checkReportParent(QStringLiteral("--out"), out);
  writeOut(renderStoredReport(database, ids, out, formats, parser.isSet(QStringLiteral("force"))) + QLatin1Char('\n'));
  return kSuccess;
}

}  // namespace koopinv::app
