// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv run: load and check the studies, compute one run per study and seed on a pool of
// threads, store each run, print them, and render their report.

#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include <unistd.h>

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/report/report_builder.h"
#include "app/run/run_executor.h"
#include "app/run/run_output.h"
#include "app/store/run_database.h"
#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"

namespace koopinv::app {
namespace {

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

}  // namespace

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
  if (parseOrHelp(parser, arguments, kRunUsage)) return kSuccess;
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
    environment.command = commandLine(QStringLiteral("run"), arguments);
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

}  // namespace koopinv::app
