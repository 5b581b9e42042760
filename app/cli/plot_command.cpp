// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv plot RUN [--case LABEL] [--series LIST] -o FILE.png|FILE.pdf: one figure of a stored
// entry's series, for a quick look or a paper, drawn by the drawing module in the report's style.
#include <QCommandLineParser>
#include <QFileInfo>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/report/render_module_loader.h"
#include "app/report/report_builder.h"
#include "app/store/run_database.h"
#include "common/errors.h"
#include "common/files.h"

namespace koopinv::app {
namespace {

const QString kPlotUsage = QStringLiteral(
    "Usage: koopinv plot RUN [--case LABEL] [--series LIST] -o FILE.png|FILE.pdf [--db PATH]\n"
    "\n"
    "One figure of a stored run's series against time, in the report's style: PNG of 1600 x 1000\n"
    "pixels or a one-page vector PDF, the bytes the same every time.\n"
    "\n"
    "Options:\n"
    "  --case LABEL   the entry (\"<case>\" or \"<case> / <reference>\", as koopinv runs show lists\n"
    "                 them); needed when the run has more than one\n"
    "  --series LIST  comma-separated, of y_d, y, y_clean, u, error (y - y_d), clean_error\n"
    "                 (C x - y_d); the errors in a panel of their own (default: y_d,y,error)\n"
    "  -o FILE        the figure, .png or .pdf; written whole or not at all\n"
    "  --db PATH      the run database (default: $KOOPINV_DB, else koopinv.sqlite here)\n"
    "\n"
    "Example: koopinv plot 3 --case default --series y_d,y,u -o run3.pdf\n");

const QStringList kSeriesNames = {QStringLiteral("y_d"), QStringLiteral("y"), QStringLiteral("y_clean"),
                                  QStringLiteral("u"), QStringLiteral("error"), QStringLiteral("clean_error")};

}  // namespace

int plotCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  addDatabaseOption(parser);
  parser.addOption({QStringLiteral("case"), QStringLiteral("the entry"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("series"), QStringLiteral("the series"), QStringLiteral("LIST")});
  parser.addOption({QStringLiteral("o"), QStringLiteral("the figure file"), QStringLiteral("FILE")});
  if (parseOrHelp(parser, arguments, kPlotUsage)) return kSuccess;
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("plot: expected one run id, got %1 arguments").arg(words.size())};
  const std::int64_t id = positiveInteger(words[0], QStringLiteral("plot"));
  if (!parser.isSet(QStringLiteral("o"))) throw UsageError{QStringLiteral("plot: -o FILE: expected the figure's file, .png or .pdf")};
  const QString out = parser.value(QStringLiteral("o"));
  const QString suffix = QFileInfo(out).suffix().toLower();
  if (suffix != QStringLiteral("png") && suffix != QStringLiteral("pdf"))
    throw UsageError{QStringLiteral("-o: expected a .png or .pdf file, got '%1'").arg(out)};
  QStringList series = kSeriesNames.mid(0, 2) << QStringLiteral("error");
  if (parser.isSet(QStringLiteral("series"))) {
    series = parser.value(QStringLiteral("series")).split(QLatin1Char(','), Qt::SkipEmptyParts);
    if (series.isEmpty()) throw UsageError{QStringLiteral("--series: expected one or more of %1, got none").arg(kSeriesNames.join(QLatin1Char(',')))};
    for (const QString& name : series)
      if (!kSeriesNames.contains(name))
        throw UsageError{QStringLiteral("--series: unknown series '%1' (expected %2)").arg(name, kSeriesNames.join(QStringLiteral(", ")))};
  }

  RunDatabase database(databasePath(parser), RunDatabase::Access::existing);
  const reports::Report report = reportFromDatabase(database, {id});
  const reports::ReportRun& run = report.runs.front();
  std::size_t entry = 0;
  if (parser.isSet(QStringLiteral("case"))) {
    const QString label = parser.value(QStringLiteral("case"));
    QStringList labels;
    entry = run.results.size();
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      labels << QString::fromStdString(run.results[i].label);
      if (labels.back() == label) entry = i;
    }
    if (entry == run.results.size())
      throw UsageError{QStringLiteral("--case: run %1 has no entry '%2' (its entries: %3)")
                           .arg(id)
                           .arg(label, labels.mid(0, 12).join(QStringLiteral(", ")) + (labels.size() > 12 ? QStringLiteral(", ...") : QString()))};
  } else if (run.results.size() > 1) {
    throw UsageError{QStringLiteral("plot: run %1 has %2 entries; --case LABEL: expected one of them (koopinv runs show %1 lists them)")
                         .arg(id)
                         .arg(run.results.size())};
  }
  const CaseResult& result = run.results[entry];
  const Tracking& tracking = result.tracking;
  const QString label = QString::fromStdString(result.label);
  if (tracking.t.size() < 2)
    throw InputError(QStringLiteral("run %1").arg(id),
                     QStringLiteral("entry '%1' has no stored series (%2); the study's store_series names the entries "
                                    "whose series are kept")
                         .arg(label, result.status == CaseStatus::identified ? QStringLiteral("identified from measurements, nothing tracked")
                                                                             : QStringLiteral("not kept")));

  reports::QuickPlot plot;
  plot.title = QStringLiteral("%1 run %2: %3").arg(run.study).arg(id).arg(label);
  plot.t = tracking.t;
  plot.windowBegin = run.specs[entry].tracking.windowBegin;
  plot.windowEnd = run.specs[entry].tracking.windowEnd;
  plot.created = run.provenance.started;
  for (const QString& name : series) {
    reports::QuickPlot::Curve curve{name, {}, false};
    if (name == QStringLiteral("y_d")) curve.values = tracking.yd;
    if (name == QStringLiteral("y")) curve.values = tracking.y;
    if (name == QStringLiteral("y_clean")) curve.values = tracking.yClean;
    if (name == QStringLiteral("u")) curve.values = tracking.u;
    if (name == QStringLiteral("error")) curve = {QStringLiteral("y - y_d"), tracking.y - tracking.yd, true};
    if (name == QStringLiteral("clean_error")) curve = {QStringLiteral("C x - y_d"), tracking.yClean - tracking.yd, true};
    plot.curves.push_back(std::move(curve));
  }
  const QByteArray bytes = renderModule().plot(plot, suffix == QStringLiteral("pdf") ? reports::QuickPlotFormat::pdf
                                                                                      : reports::QuickPlotFormat::png);
  try {
    writeFileAtomically(out, bytes);
  } catch (const FileError& error) {
    throw InputError(QStringLiteral("-o"), QString::fromUtf8(error.what()));
  }
  writeErr(QStringLiteral("koopinv: plot: %1\n").arg(out));
  return kSuccess;
}

}  // namespace koopinv::app
