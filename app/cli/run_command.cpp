// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv run: load and check the studies, estimate what each run costs, then compute one run
// per study and seed on a pool of threads, storing and printing each run as it completes, and
// render their report. SIGINT / SIGTERM stop the work: completed runs are kept, none is partial.

#include <algorithm>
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
#include "app/report/report_folder.h"
#include "app/run/interruption.h"
#include "app/run/run_costs.h"
#include "app/run/run_executor.h"
#include "app/run/run_output.h"
#include "app/store/run_database.h"
#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"
#include "common/json_text.h"
#include "common/version.h"

namespace koopinv::app {
namespace {

const QString kRunUsage = QStringLiteral(
    "Usage: koopinv run [STUDY...] [--seed N | --seeds A-B] [--threads N] [--check] [--json | --jsonl]\n"
    "                   [--db PATH | --no-store] [--out DIR [--force] | --no-report] [--resume]\n"
    "                   [--shard I/N] [--allow-large] [--strict]\n"
    "\n"
    "STUDY is a built-in study name (koopinv studies) or a study file path; default: paper\n"
    "(paper-nominal, paper-disturbed and paper-monte-carlo). One run per study and seed; each\n"
    "run is stored and printed as soon as it is complete.\n"
    "\n"
    "Options:\n"
    "  --seed N       the seed of every run (default: the study's \"seed\")\n"
    "  --seeds A-B    one run per seed A, A+1, ..., B\n"
    "  --threads N    worker threads (default: the number of cores); results do not depend on it\n"
    "  --check        validate and run nothing: each resolved study on stdout (a study file that\n"
    "                 replays the run), what each run costs on stderr\n"
    "  --json         machine-readable output on stdout, one document at the end\n"
    "  --jsonl        machine-readable output on stdout, one JSON object per run as it completes\n"
    "  --db PATH      the run database (default: $KOOPINV_DB, else koopinv.sqlite here)\n"
    "  --no-store     do not store the runs (and so make no report)\n"
    "  --out DIR      render the report into DIR/<name>-<first run id>/ (default: koopinv-out);\n"
    "                 a folder of that name is kept: the report goes to <name>-<id>~2, ~3, ...\n"
    "  --force        replace the report folder of that name, whole, once the new one is complete\n"
    "  --no-report    store the runs but render no report\n"
    "  --resume       skip every run (resolved study, seed, code version) stored already\n"
    "  --shard I/N    compute shard I of N of the work into the shard database --db PATH;\n"
    "                 koopinv db merge assembles the shards into complete runs\n"
    "  --allow-large  run even when a run's memory estimate exceeds half of this machine's memory\n"
    "  --strict       exit 1 when a result has warnings (docs/diagnostics.md); the runs are\n"
    "                 computed, stored and reported as usual\n"
    "  -h, --help     this help\n"
    "\n"
    "Exit codes: 0 success, 1 warnings with --strict (the runs are kept), 2 the input or the\n"
    "environment cannot be used (runs completed before the problem are kept), 3 internal failure,\n"
    "130 / 143 interrupted by SIGINT / SIGTERM (completed runs are kept; --resume continues).\n");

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

/// Shard I of N (1-based I).
struct Shard {
  int index = 0, count = 0;
  bool active() const { return count > 0; }
};

Shard shardOption(const QCommandLineParser& parser) {
  if (!parser.isSet(QStringLiteral("shard"))) return {};
  const QString text = parser.value(QStringLiteral("shard"));
  const QRegularExpressionMatch match = QRegularExpression(QStringLiteral("^(\\d{1,6})/(\\d{1,6})$")).match(text);
  const int index = match.hasMatch() ? match.captured(1).toInt() : 0;
  const int count = match.hasMatch() ? match.captured(2).toInt() : 0;
  if (index < 1 || count < 1 || index > count)
    throw UsageError{QStringLiteral("--shard: expected I/N with 1 <= I <= N (at most 999999), got '%1'").arg(text)};
  return Shard{index, count};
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

/// An argument as a POSIX shell reads it back.
QString shellWord(const QString& word) {
  if (!word.isEmpty() && QRegularExpression(QStringLiteral("^[A-Za-z0-9_./:=@%+,-]+$")).match(word).hasMatch()) return word;
  QString quoted = word;
  quoted.replace(QLatin1Char('\''), QStringLiteral("'\\''"));
  return QLatin1Char('\'') + quoted + QLatin1Char('\'');
}

/// The command that continues an interrupted `koopinv run`: the same one, with --resume when
/// `resume` (a shard run again skips its stored parts without it).
QString continueCommand(const QStringList& arguments, bool resume) {
  QStringList words{QStringLiteral("koopinv"), QStringLiteral("run")};
  for (const QString& a : arguments.mid(1)) words << shellWord(a);
  if (resume && !arguments.contains(QStringLiteral("--resume"))) words << QStringLiteral("--resume");
  return words.join(QLatin1Char(' '));
}

/// "paper-nominal seed 1: run 4" (or "part 4"), a line of the lists of what was kept.
QString storedLine(const LoadedStudy& study, std::uint64_t seed, bool part, std::int64_t id) {
  return QStringLiteral("%1 seed %2: %3 %4")
      .arg(QString::fromStdString(study.study.name))
      .arg(seed)
      .arg(part ? QStringLiteral("part") : QStringLiteral("run"))
      .arg(id);
}

/// One line per stored run (or part): "  paper-nominal seed 1: run 4".
QString storedList(const std::vector<QString>& stored) {
  QString text;
  for (const QString& line : stored) text += QStringLiteral("  %1\n").arg(line);
  return text;
}

/// The (study, seed) runs of the invocation, before shards and --resume choose among them.
std::vector<RunRequest> allRequests(const std::vector<LoadedStudy>& studies,
                                    const std::optional<std::vector<std::uint64_t>>& seeds) {
  std::vector<RunRequest> requests;
  for (const LoadedStudy& loaded : studies) {
    // --seed/--seeds, else the study's list of seeds, else its seed.
    std::vector<std::uint64_t> runSeeds{loaded.study.seed};
    if (seeds) {
      runSeeds = *seeds;
    } else if (!loaded.study.seeds.empty()) {
      runSeeds = loaded.study.seeds;
    }
    for (const std::uint64_t seed : runSeeds) requests.push_back({&loaded, seed, true, {}});
  }
  return requests;
}

/// Shard I of N takes every N-th nest of the invocation (the cases that differ only in M, or a
/// case alone: the units of work, caseNests), counted over all runs in order: the N shards
/// together compute every case once, each nest in one shard, and a study with one seed spreads
/// too.
void chooseShard(std::vector<RunRequest>& requests, const Shard& shard) {
  std::size_t unit = 0;
  for (RunRequest& request : requests) {
    const std::vector<std::vector<std::size_t>> nests = caseNests(request);
    request.allCases = false;
    for (std::size_t n = 0; n < nests.size(); ++n, ++unit)
      if (unit % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index - 1))
        request.cases.insert(request.cases.end(), nests[n].begin(), nests[n].end());
    std::sort(request.cases.begin(), request.cases.end());
  }
}

}  // namespace

int runCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("seed"), QStringLiteral("seed"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("seeds"), QStringLiteral("seeds"), QStringLiteral("A-B")});
  parser.addOption({QStringLiteral("threads"), QStringLiteral("threads"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("check"), QStringLiteral("validate only")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("jsonl"), QStringLiteral("one JSON object per run")});
  parser.addOption({QStringLiteral("no-store"), QStringLiteral("do not store the runs")});
  parser.addOption({QStringLiteral("no-report"), QStringLiteral("render no report")});
  parser.addOption({QStringLiteral("out"), QStringLiteral("the report folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("force"), QStringLiteral("replace the report folder")});
  parser.addOption({QStringLiteral("resume"), QStringLiteral("skip the runs stored already")});
  parser.addOption({QStringLiteral("shard"), QStringLiteral("shard I of N"), QStringLiteral("I/N")});
  parser.addOption({QStringLiteral("allow-large"), QStringLiteral("run large studies")});
  parser.addOption({QStringLiteral("strict"), QStringLiteral("exit 1 on warnings")});
  addDatabaseOption(parser);
  if (parseOrHelp(parser, arguments, kRunUsage)) return kSuccess;
  const bool json = parser.isSet(QStringLiteral("json"));
  const bool strict = parser.isSet(QStringLiteral("strict"));
  const bool jsonl = parser.isSet(QStringLiteral("jsonl"));
  if (json && jsonl) throw UsageError{QStringLiteral("--json and --jsonl: expected one of them, got both")};
  const std::optional<std::vector<std::uint64_t>> seeds = seedOption(parser);
  const int threads = threadOption(parser);
  const Shard shard = shardOption(parser);
  const bool resume = parser.isSet(QStringLiteral("resume"));
  const bool store = !parser.isSet(QStringLiteral("no-store"));
  if (!store && parser.isSet(QStringLiteral("db")))
    throw UsageError{QStringLiteral("--db and --no-store: expected one of them, got both")};
  if (!store && resume) throw UsageError{QStringLiteral("--resume: expected runs to be stored, got --no-store")};
  if (shard.active() && !store) throw UsageError{QStringLiteral("--shard: expected a shard database, got --no-store")};
  if (shard.active() && !parser.isSet(QStringLiteral("db")))
    throw UsageError{QStringLiteral("--shard: expected --db PATH, the shard's own database file")};
  if (shard.active() && resume)
    throw UsageError{QStringLiteral("--shard and --resume: expected one of them, got both (a shard run again skips the parts its file holds)")};
  // A report draws stored runs only: --no-store implies --no-report, and so do shards, which store parts.
  const bool report = store && !shard.active() && !parser.isSet(QStringLiteral("no-report"));
  if (parser.isSet(QStringLiteral("out")) && !report)
    throw UsageError{QStringLiteral("--out: no report is rendered with --no-report, --no-store or --shard")};
  if (parser.isSet(QStringLiteral("force")) && !report)
    throw UsageError{QStringLiteral("--force: no report is rendered with --no-report, --no-store or --shard")};
  const bool force = parser.isSet(QStringLiteral("force"));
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
  // The report's place is checked before anything is computed or stored.
  if (report) checkReportParent(QStringLiteral("--out"), out);
  std::vector<RunRequest> requests = allRequests(studies, seeds);
  if (shard.active()) chooseShard(requests, shard);

  // What every run costs, before any of it is computed.
  const std::vector<RunCost> costs = estimateRunCosts(requests, threads, store);
  if (parser.isSet(QStringLiteral("check"))) {
    QJsonArray resolved;
    QString text;
    // stdout: the resolved studies alone, each a study file that replays its runs; what is
    // said of them goes to stderr.
    QString status;
    for (const LoadedStudy& loaded : studies) {
      resolved.append(loaded.resolved);
      status += QStringLiteral("%1 (%2): valid, %3 case(s)\n")
                    .arg(QString::fromStdString(loaded.study.name), loaded.source)
                    .arg(loaded.study.cases.size());
      text += readableJson(loaded.resolved);
    }
    if (!json) writeErr(status);
    writeErr(costsText(costs, availableMemory()));
    if (json) {
      writeJson(QJsonObject{{QStringLiteral("studies"), resolved}, {QStringLiteral("costs"), costsJson(costs)}});
    } else {
      writeOut(text);
    }
    return kSuccess;
  }
  if (!parser.isSet(QStringLiteral("allow-large"))) refuseLargeRuns(costs, availableMemory());

  // The database is opened (and created) before anything is computed, so a bad location
  // fails at once.
  std::optional<RunDatabase> database;
  if (store) database.emplace(databasePath(parser), shard.active() ? RunDatabase::Access::shard : RunDatabase::Access::create);

  // --resume: the runs stored complete already, by the same code, are not computed again.
  // A shard run again into its own file skips the parts that file holds.
  std::vector<QString> skipped;
  std::vector<std::int64_t> skippedIds;  // the runs --resume found, drawn in the report too
  if (resume || shard.active()) {
    std::vector<RunRequest> remaining;
    for (RunRequest& request : requests) {
      const std::optional<std::int64_t> id =
          shard.active() ? database->findPart(request.study->resolved, request.seed, codeVersion(), shard.index, shard.count)
                         : database->findRun(request.study->resolved, request.seed, codeVersion());
      if (id) {
        if (!shard.active()) skippedIds.push_back(*id);
        skipped.push_back(storedLine(*request.study, request.seed, shard.active(), *id));
      } else {
        remaining.push_back(std::move(request));
      }
    }
    requests = std::move(remaining);
    if (!skipped.empty())
      writeErr(QStringLiteral("koopinv: %1 %2 stored already, not computed again:\n%3")
                   .arg(skipped.size())
                   .arg(shard.active() ? QStringLiteral("part(s) of this shard") : QStringLiteral("run(s)"))
                   .arg(storedList(skipped)));
  }

  RunProvenance environment = currentProvenance();
  environment.threads = threads;
  environment.command = commandLine(QStringLiteral("run"), arguments);
  std::vector<std::int64_t> ids;
  std::vector<QString> stored;  // "<study> seed <s>: run <id>", for the lists of what was kept
  QJsonArray documents;
  double seconds = 0.0;
  std::size_t entries = 0, done = 0;
  int warningTotal = 0;
  // Each run is stored in one transaction as soon as it is complete, then printed.
  const CompletedCallback completed = [&](RunResult&& run) {
    std::optional<std::int64_t> id;
    if (database) {
      id = shard.active() ? database->storePart(storedPart(run, environment, shard.index, shard.count))
                          : database->storeRun(storedRun(run, environment));
      ids.push_back(*id);
      stored.push_back(storedLine(*run.study, run.seed, shard.active(), *id));
    }
    ++done;
    warningTotal += warningCount(run);
    writeErr(warningsText(run));
    seconds += run.computeSeconds;
    entries += run.cases.size();
    if (json || jsonl) {
      QJsonObject object = runJson(run);
      object[QStringLiteral("run_id")] = id && !shard.active() ? QJsonValue(static_cast<qint64>(*id)) : QJsonValue();
      if (shard.active()) {
        object[QStringLiteral("part_id")] = static_cast<qint64>(*id);
        object[QStringLiteral("shard")] = QStringLiteral("%1/%2").arg(shard.index).arg(shard.count);
      }
      if (jsonl) {
        writeOut(QString::fromUtf8(QJsonDocument(object).toJson(QJsonDocument::Compact)) + QLatin1Char('\n'));
      } else {
        documents.append(object);
      }
    } else {
      QString where;
      if (database)
        where = shard.active() ? QStringLiteral("  stored as part %1 (shard %2/%3) in %4\n").arg(*id).arg(shard.index).arg(shard.count).arg(database->path())
                               : QStringLiteral("  stored as run %1 in %2\n").arg(*id).arg(database->path());
      writeOut(runSummary(run) + where + QLatin1Char('\n'));
    }
  };

  int interruptedBy = 0;
  {
    WorkPool* running = nullptr;
    Interruption interruption([&running](int) {
      if (running) running->cancel();
    });
    WorkPool pool(threads);
    running = &pool;
    if (interruption.signal() != 0) pool.cancel();  // a signal before the pool existed
    try {
      executeRuns(requests, pool, completed, progressBar());
    } catch (const Cancelled&) {
    } catch (const InputError& error) {
      // The environment failed under the work (a full disk, a database made read-only): what
      // was stored before is kept.
      if (!stored.empty())
        throw InputError(error.path(), error.reason() + QStringLiteral("\n%1 %2 completed before the problem are kept:\n%3")
                                                            .arg(stored.size())
                                                            .arg(shard.active() ? QStringLiteral("part(s)") : QStringLiteral("run(s)"))
                                                            .arg(storedList(stored).chopped(1)));
      throw;
    }
    running = nullptr;
    interruptedBy = interruption.signal();
  }

  if (json) {
    QJsonObject document{{QStringLiteral("runs"), documents}, {QStringLiteral("interrupted"), interruptedBy != 0}};
    writeJson(document);
  } else if (!jsonl) {
    writeOut(QStringLiteral("%1 run(s), %2 case(s), %3 ms of compute on %4 thread(s)\n")
                 .arg(done)
                 .arg(entries)
                 .arg(seconds * 1e3, 0, 'f', 1)
                 .arg(threads));
  }
  if (interruptedBy != 0) {
    QString message = QStringLiteral("koopinv: interrupted by %1: %2 of %3 %4 complete and stored, no partial one\n")
                          .arg(QString::fromLatin1(signalName(interruptedBy)))
                          .arg(stored.size())
                          .arg(requests.size())
                          .arg(shard.active() ? QStringLiteral("part(s)") : QStringLiteral("run(s)"));
    message += storedList(stored);
    if (!database) {
      message += QStringLiteral("nothing was stored (--no-store)\n");
    } else if (shard.active()) {
      message += QStringLiteral("continue with the same command; it skips the parts stored already:\n  %1\n")
                     .arg(continueCommand(arguments, false));
    } else {
      message += QStringLiteral("continue with:\n  %1\n").arg(continueCommand(arguments, true));
    }
    writeErr(message);
    return interruptedBy == SIGINT ? kInterrupted : kTerminated;
  }
  if (report && !(ids.empty() && skippedIds.empty())) {
    // The runs of the invocation, in the order of the studies and seeds: those found stored
    // and those just computed.
    std::vector<std::int64_t> shown = skippedIds;
    shown.insert(shown.end(), ids.begin(), ids.end());
    std::sort(shown.begin(), shown.end());
    const QString path = renderStoredReport(*database, shown, out, reports::FigureFormats::all, force);
    writeErr(QStringLiteral("koopinv: report: %1\n").arg(path));
  }
  if (strict && warningTotal > 0) {
    writeErr(QStringLiteral("koopinv: --strict: %1 warning(s) above; the runs were computed%2\n")
                 .arg(warningTotal)
                 .arg(database ? QStringLiteral(" and stored") : QString()));
    return kWarnings;
  }
  return kSuccess;
}

}  // namespace koopinv::app
