// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/cli.h"

#include <exception>
#include <optional>
#include <memory>
#include <thread>

#include <unistd.h>

#include <QCommandLineParser>
#include <QDateTime>
#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>
#include <QtGlobal>

#include <Eigen/Core>

#include "app/study/builtin_studies.h"
#include "app/cli/command_line.h"
#include "app/cli/compare_command.h"
#include "app/cli/exit_codes.h"
#include "app/run/report_builder.h"
#include "app/cli/rig_commands.h"
#include "app/store/run_database.h"
#include "app/run/run_executor.h"
#include "app/cli/runs_command.h"
#include "app/run/run_output.h"
#include "app/study/study_file.h"
#include "common/version.h"

namespace koopinv::app {
namespace {

const QString kUsage = QStringLiteral(
    "Usage: koopinv COMMAND [OPTIONS]\n"
    "\n"
    "Data-driven output tracking of linear non-minimum-phase systems with the Koopman-type\n"
    "inverse operator u(t) = <K, Phi(t)>, K identified from plant experiments (K^T = O_d O^+).\n"
    "\n"
    "Commands:\n"
    "  run [STUDY...]       identify K and track the reference for each study (default: paper),\n"
    "                       storing each run in the run database\n"
    "  runs list|show|diff|export|delete\n"
    "                       browse the run database (koopinv runs --help)\n"
    "  report ID...         render one report for stored runs (koopinv report --help)\n"
    "  compare REF NEW      compare figures with their references (koopinv compare --help)\n"
    "  db check             check the run database's integrity and schema version\n"
    "  studies              list the built-in studies\n"
    "  studies show NAME    print a built-in study file (a template for your own)\n"
    "\n"
    "On a real plant (koopinv COMMAND --help):\n"
    "  design STUDY --out PLAN           the experiments to apply, as CSV files, with PLAN.txt\n"
    "  identify PLAN [--measured DIR]    K from the measured outputs, stored as a run\n"
    "  feedforward RUN --reference REF -o u.csv\n"
    "                                    the input u = <K, Phi> for a desired trajectory\n"
    "  simulate-rig STUDY PLAN --out DIR play the rig in simulation (or --apply u.csv -o y.csv)\n"
    "\n"
    "Options:\n"
    "  -h, --help           this help (koopinv COMMAND --help for a command's options)\n"
    "  --version            the version of koopinv and of its libraries\n"
    "\n"
    "Exit codes: 0 success, 1 differences found (commands that compare), 2 invalid input,\n"
    "3 internal failure.\n");

const QString kRunUsage = QStringLiteral(
    "Usage: koopinv run [STUDY...] [--seed N | --seeds A-B] [--threads N] [--check] [--json]\n"
    "                   [--db PATH | --no-store] [--out DIR | --no-report]\n"
    "\n"
    "STUDY is a built-in study name (koopinv studies) or a study file path; default: paper\n"
    "(paper-nominal, paper-disturbed and paper-monte-carlo). One run per study and seed.\n"
    "\n"
    "Options:\n"
    "  --seed N       the seed of every run (default: the study's \"seed\")\n"
    "  --seeds A-B    one run per seed A, A+1, ..., B\n"
    "  --threads N    worker threads (default: the number of cores); results do not depend on it\n"
    "  --check        validate and print the resolved studies without running them\n"
    "  --json         machine-readable output on stdout\n"
    "  --db PATH      the run database (default: $KOOPINV_DB, else koopinv.sqlite here)\n"
    "  --no-store     do not store the runs (and so make no report)\n"
    "  --out DIR      render the report into DIR/<name>-<first run id>/ (default: koopinv-out)\n"
    "  --no-report    store the runs but render no report\n"
    "  -h, --help     this help\n");

int threadOption(const QCommandLineParser& parser) {
  if (!parser.isSet(QStringLiteral("threads"))) {
    const unsigned cores = std::thread::hardware_concurrency();
    return cores > 0 ? static_cast<int>(cores) : 1;
  }
  const QString text = parser.value(QStringLiteral("threads"));
  bool ok = false;
  const int value = text.toInt(&ok);
  if (!ok || value < 1 || value > 1024)
    throw UsageError{QStringLiteral("--threads: expected an integer from 1 to 1024, got '%1'").arg(text)};
  return value;
}

/// The seeds of --seed / --seeds, or nothing for "the study's own".
std::optional<std::vector<std::uint64_t>> seedOption(const QCommandLineParser& parser) {
  const bool one = parser.isSet(QStringLiteral("seed"));
  const bool range = parser.isSet(QStringLiteral("seeds"));
  if (one && range) throw UsageError{QStringLiteral("--seed and --seeds: expected one of them, got both")};
  if (one) return std::vector<std::uint64_t>{parseSeed(parser.value(QStringLiteral("seed")), QStringLiteral("--seed"))};
  if (!range) return std::nullopt;
  const QString text = parser.value(QStringLiteral("seeds"));
  const QRegularExpressionMatch match =
      QRegularExpression(QStringLiteral("^(\\d+)-(\\d+)$")).match(text);
  if (!match.hasMatch())
    throw UsageError{QStringLiteral("--seeds: expected a range A-B of non-negative integers, got '%1'").arg(text)};
  const std::uint64_t first = parseSeed(match.captured(1), QStringLiteral("--seeds"));
  const std::uint64_t last = parseSeed(match.captured(2), QStringLiteral("--seeds"));
  if (first > last || last - first >= 100000)
    throw UsageError{QStringLiteral("--seeds: expected A <= B and at most 100000 seeds, got '%1'").arg(text)};
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = first; s <= last; ++s) seeds.push_back(s);
  return seeds;
}

int studiesCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  const QStringList positional = parser.positionalArguments();
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(QStringLiteral("Usage: koopinv studies [--json]\n       koopinv studies show NAME\n"));
    return kSuccess;
  }
  if (positional.isEmpty()) {
    QJsonArray list;
    QString text;
    for (const QString& name : builtinStudyNames()) {
      const LoadedStudy loaded = loadStudy(name);
      const QString description = QString::fromStdString(loaded.study.description);
      list.append(QJsonObject{{QStringLiteral("name"), name},
                              {QStringLiteral("description"), description},
                              {QStringLiteral("cases"), static_cast<int>(loaded.study.cases.size())}});
      text += QStringLiteral("%1  %2\n").arg(name, -20).arg(description);
    }
    for (const QString& alias : builtinStudyAliases()) {
      const QStringList members = expandStudyName(alias);
      list.append(QJsonObject{{QStringLiteral("name"), alias},
                              {QStringLiteral("studies"), QJsonArray::fromStringList(members)}});
      text += QStringLiteral("%1  the studies %2\n").arg(alias, -20).arg(members.join(QStringLiteral(", ")));
    }
    if (parser.isSet(QStringLiteral("json"))) {
      writeJson(QJsonObject{{QStringLiteral("studies"), list}});
    } else {
      writeOut(text);
    }
    return kSuccess;
  }
  if (positional.size() == 2 && positional[0] == QStringLiteral("show")) {
    const QString& name = positional[1];
    if (builtinStudyAliases().contains(name)) {
      throw UsageError{QStringLiteral("studies show: '%1' names several studies (%2); expected one of them")
                           .arg(name, expandStudyName(name).join(QStringLiteral(", ")))};
    }
    const std::optional<QByteArray> text = builtinStudyText(name);
    if (!text) {
      throw UsageError{QStringLiteral("studies show: no built-in study named '%1' (built-in studies: %2)")
                           .arg(name, builtinStudyNames().join(QStringLiteral(", ")))};
    }
    writeOut(QString::fromUtf8(*text));
    return kSuccess;
  }
  throw UsageError{QStringLiteral("studies: expected no argument or 'show NAME', got '%1'")
                       .arg(positional.join(QLatin1Char(' ')))};
}

/// A progress bar on stderr for runs that take more than a moment, when stderr is a terminal.
ProgressCallback progressBar() {
  if (!isatty(fileno(stderr))) return {};
  const auto start = std::chrono::steady_clock::now();
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(start);
  return [start, last](std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (now - start < std::chrono::seconds(1) || (done < total && now - *last < std::chrono::milliseconds(100))) return;
    *last = now;
    constexpr int width = 40;
    const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
    writeErr(QStringLiteral("\r[%1%2] %3/%4 cases%5")
                 .arg(QString(filled, QLatin1Char('=')), QString(width - filled, QLatin1Char(' ')))
                 .arg(done)
                 .arg(total)
                 .arg(done == total ? QStringLiteral("\n") : QString()));
  };
}

/// Renders the stored runs `ids` into out/<name>-<first id>/ and returns the path of the main
/// file (report.pdf, or the folder when only PNGs are asked for).
QString renderStoredReport(RunDatabase& database, const std::vector<std::int64_t>& ids, const QString& out,
                           reports::FigureFormats formats) {
  const reports::Report report = reportFromDatabase(database, ids);
  const QString directory = reportDirectory(out, report);
  const QStringList files = reports::renderReport(report, directory, formats);
  return formats == reports::FigureFormats::png ? directory : files.front();
}

/// The stored form of a computed run: its results with the study document, the case
/// overrides as written, the times and the environment.
StoredRun storedRun(const RunResult& run, const RunProvenance& environment) {
  StoredRun stored;
  const LoadedStudy& loaded = *run.study;
  stored.study = QString::fromStdString(loaded.study.name);
  stored.document = loaded.resolved;
  stored.source = loaded.source;
  stored.seed = run.seed;
  stored.provenance = environment;
  stored.provenance.started = utcTime(run.started);
  stored.provenance.finished = utcTime(run.finished);
  stored.provenance.wallSeconds = std::chrono::duration<double>(run.finished - run.started).count();
  stored.provenance.computeSeconds = run.computeSeconds;
  const QJsonArray cases = loaded.resolved[QStringLiteral("cases")].toArray();
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    // The overrides as written; the points of a sweep are derived from the stored study.
    const std::size_t caseIndex = run.caseOf[i];
    QJsonObject overrides = caseIndex < static_cast<std::size_t>(cases.size()) && !loaded.resolved.contains(QStringLiteral("sweep"))
                                ? cases[static_cast<qsizetype>(caseIndex)].toObject()
                                : QJsonObject{};
    overrides.remove(QStringLiteral("label"));
    StoredCase c{overrides, run.cases[i]};
    if (!loaded.storeSeries[caseIndex])
      for (const SeriesField& field : kTrackingSeries) (c.result.tracking.*field.values).resize(0);
    stored.cases.push_back(std::move(c));
  }
  return stored;
}

int runCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("seed"), QStringLiteral("seed"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("seeds"), QStringLiteral("seeds"), QStringLiteral("A-B")});
  parser.addOption({QStringLiteral("threads"), QStringLiteral("threads"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("check"), QStringLiteral("validate only")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("no-store"), QStringLiteral("do not store the runs")});
  parser.addOption({QStringLiteral("no-report"), QStringLiteral("render no report")});
  parser.addOption({QStringLiteral("out"), QStringLiteral("the report folder"), QStringLiteral("DIR")});
  addDatabaseOption(parser);
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kRunUsage);
    return kSuccess;
  }
  const bool json = parser.isSet(QStringLiteral("json"));
  const std::optional<std::vector<std::uint64_t>> seeds = seedOption(parser);
  const int threads = threadOption(parser);
  const bool store = !parser.isSet(QStringLiteral("no-store"));
  if (!store && parser.isSet(QStringLiteral("db")))
    throw UsageError{QStringLiteral("--db and --no-store: expected one of them, got both")};
  // A report draws stored runs only: --no-store implies --no-report.
  const bool report = store && !parser.isSet(QStringLiteral("no-report"));
  if (parser.isSet(QStringLiteral("out")) && !report)
    throw UsageError{QStringLiteral("--out: no report is rendered with --no-report or --no-store")};
  const QString out = parser.isSet(QStringLiteral("out")) ? parser.value(QStringLiteral("out")) : QStringLiteral("koopinv-out");

  QStringList names = parser.positionalArguments();
  if (names.isEmpty()) names << QStringLiteral("paper");
  // Load and validate everything before computing anything.
  std::vector<LoadedStudy> studies;
  for (const QString& argument : names)
    for (const QString& name : expandStudyName(argument)) studies.push_back(loadStudy(name));
  for (const LoadedStudy& loaded : studies)
    for (const std::string& warning : loaded.warnings)
      writeErr(QStringLiteral("koopinv: warning: %1: %2\n")
                   .arg(QString::fromStdString(loaded.study.name), QString::fromStdString(warning)));

  if (parser.isSet(QStringLiteral("check"))) {
    QJsonArray resolved;
    QString text;
    for (const LoadedStudy& loaded : studies) {
      resolved.append(loaded.resolved);
      text += QStringLiteral("%1 (%2): valid, %3 case(s)\n")
                  .arg(QString::fromStdString(loaded.study.name), loaded.source)
                  .arg(loaded.study.cases.size());
      text += QString::fromUtf8(QJsonDocument(loaded.resolved).toJson(QJsonDocument::Indented));
    }
    if (json) {
      writeJson(QJsonObject{{QStringLiteral("studies"), resolved}});
    } else {
      writeOut(text);
    }
    return kSuccess;
  }

  // The database is opened (and created) before anything is computed, so a bad location
  // fails at once.
  std::optional<RunDatabase> database;
  if (store) database.emplace(databasePath(parser), RunDatabase::Access::create);

  std::vector<RunRequest> requests;
  for (const LoadedStudy& loaded : studies) {
    // --seed/--seeds, else the study's list of seeds, else its seed.
    std::vector<std::uint64_t> runSeeds{loaded.study.seed};
    if (seeds) {
      runSeeds = *seeds;
    } else if (!loaded.study.seeds.empty()) {
      runSeeds = loaded.study.seeds;
    }
    for (const std::uint64_t seed : runSeeds) requests.push_back({&loaded, seed});
  }
  const std::vector<RunResult> runs = executeRuns(requests, threads, progressBar());

  // Each run is one transaction: stored whole, or (failed, interrupted) not at all.
  std::vector<std::int64_t> ids;
  if (database) {
    RunProvenance environment = currentProvenance();
    environment.threads = threads;
    environment.command = (QStringList{QStringLiteral("koopinv"), QStringLiteral("run")} + arguments.mid(1)).join(QLatin1Char(' '));
    for (const RunResult& run : runs) ids.push_back(database->storeRun(storedRun(run, environment)));
  }

  if (json) {
    QJsonArray array;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      QJsonObject run = runJson(runs[i]);
      run[QStringLiteral("run_id")] = database ? QJsonValue(static_cast<qint64>(ids[i])) : QJsonValue();
      array.append(run);
    }
    writeJson(QJsonObject{{QStringLiteral("runs"), array}});
  } else {
    double seconds = 0.0;
    std::size_t cases = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunResult& run = runs[i];
      QString stored = database ? QStringLiteral("  stored as run %1 in %2\n").arg(ids[i]).arg(database->path()) : QString();
      writeOut(runSummary(run) + stored + QLatin1Char('\n'));
      seconds += run.computeSeconds;
      cases += run.cases.size();
    }
    writeOut(QStringLiteral("%1 run(s), %2 case(s), %3 ms of compute on %4 thread(s)\n")
                 .arg(runs.size())
                 .arg(cases)
                 .arg(seconds * 1e3, 0, 'f', 1)
                 .arg(threads));
  }
  if (report) {
    const QString path = renderStoredReport(*database, ids, out, reports::FigureFormats::all);
    writeErr(QStringLiteral("koopinv: report: %1\n").arg(path));
  }
  return kSuccess;
}

const QString kReportUsage = QStringLiteral(
    "Usage: koopinv report ID... [--out DIR] [--format pdf|png|all] [--db PATH]\n"
    "\n"
    "Renders one report of the stored runs ID... from the database alone into\n"
    "DIR/<name>-<first id>/ (default DIR: koopinv-out): report.pdf and every figure as PDF\n"
    "(pdf), every figure as PNG (png), or all of them (all, the default).\n");

int reportCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the report folder"), QStringLiteral("DIR"), QStringLiteral("koopinv-out")});
  parser.addOption({QStringLiteral("format"), QStringLiteral("pdf, png or all"), QStringLiteral("FORMAT"), QStringLiteral("all")});
  addDatabaseOption(parser);
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kReportUsage);
    return kSuccess;
  }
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
  RunDatabase database(databasePath(parser), RunDatabase::Access::existing);
  writeOut(renderStoredReport(database, ids, parser.value(QStringLiteral("out")), formats) + QLatin1Char('\n'));
  return kSuccess;
}

QString versionText() {
  return QStringLiteral("%1\nEigen %2.%3.%4, Qt %5 (built with %6), %7\n")
      .arg(softwareName())
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION)
      .arg(QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
           QStringLiteral("compiler " __VERSION__));
}

}  // namespace

int runCli(const QStringList& arguments) {
  try {
    const QString command = arguments.size() > 1 ? arguments[1] : QString();
    const QStringList rest = QStringList{arguments.value(0)} + arguments.mid(2);
    if (command == QStringLiteral("--help") || command == QStringLiteral("-h") || command == QStringLiteral("help")) {
      writeOut(kUsage);
      return kSuccess;
    }
    if (command == QStringLiteral("--version")) {
      writeOut(versionText());
      return kSuccess;
    }
    if (command == QStringLiteral("run")) return runCommand(rest);
    if (command == QStringLiteral("studies")) return studiesCommand(rest);
    if (command == QStringLiteral("runs")) return runsCommand(QStringList{arguments.value(0)} + arguments.mid(2));
    if (command == QStringLiteral("db")) return dbCommand(QStringList{arguments.value(0)} + arguments.mid(2));
    if (command == QStringLiteral("report")) return reportCommand(rest);
    if (command == QStringLiteral("compare")) return compareCommand(rest);
    if (command == QStringLiteral("design")) return designCommand(rest);
    if (command == QStringLiteral("simulate-rig")) return simulateRigCommand(rest);
    if (command == QStringLiteral("identify")) return identifyCommand(rest);
    if (command == QStringLiteral("feedforward")) return feedforwardCommand(rest);
    if (command.isEmpty()) throw UsageError{QStringLiteral("expected a command")};
    throw UsageError{QStringLiteral("unknown command '%1' (expected run, runs, report, compare, db, studies, design, simulate-rig, identify or feedforward)").arg(command)};
  } catch (const UsageError& error) {
    writeErr(QStringLiteral("koopinv: error: %1\nTry 'koopinv --help'.\n").arg(error.message));
    return kInvalidInput;
  } catch (const InputError& error) {
    writeErr(QStringLiteral("koopinv: error: %1\n").arg(QString::fromUtf8(error.what())));
    return kInvalidInput;
  } catch (const std::exception& error) {
    writeErr(QStringLiteral("koopinv: internal failure: %1\n").arg(QString::fromUtf8(error.what())));
    return kInternalFailure;
  }
}

}  // namespace koopinv::app
