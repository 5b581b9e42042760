// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv identify: K from the outputs a rig measured for a plan, stored as a measured run.

#include <algorithm>
#include <chrono>
#include <thread>

#include <QCommandLineParser>
#include <QFileInfo>
#include <QJsonArray>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/rig/measurements.h"
#include "app/rig/plan.h"
#include "app/run/run_executor.h"
#include "app/run/run_output.h"
#include "app/store/run_database.h"
#include "core/diagnostics.h"
#include "core/study.h"
#include "core/work_pool.h"

namespace koopinv::app {
namespace {

const QString kIdentifyUsage = QStringLiteral(
    "Usage: koopinv identify PLAN_DIR [--measured DIR] [--interpolate] [--db PATH] [--json]\n"
    "\n"
    "Identifies K from measured outputs: reads experiment-NN.rep-M.csv (t,y) for every experiment\n"
    "and repetition of the plan from DIR (default: PLAN_DIR), checks the plan's files against their\n"
    "SHA-256, reads y at the plan's reading times (exactly, or with --interpolate linearly),\n"
    "averages the repetitions (Theorem 2) and fits K^T = O_d O^+ (Eq. (29)) with the study's\n"
    "settings. The run is stored with source \"measured\", the manifest and the files' hashes.\n");

/// A resolved study document without its test references (tracking.references, in the study
/// and in its one case).
QJsonObject withoutTestReferences(QJsonObject document) {
  QJsonObject tracking = document[QStringLiteral("tracking")].toObject();
  tracking.remove(QStringLiteral("references"));
  document[QStringLiteral("tracking")] = tracking;
  QJsonArray cases = document[QStringLiteral("cases")].toArray();
  QJsonObject only = cases.at(0).toObject();
  if (only.contains(QStringLiteral("tracking"))) {
    QJsonObject caseTracking = only[QStringLiteral("tracking")].toObject();
    caseTracking.remove(QStringLiteral("references"));
    only[QStringLiteral("tracking")] = caseTracking;
  }
  cases[0] = only;
  document[QStringLiteral("cases")] = cases;
  return document;
}

}  // namespace

int identifyCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("measured"), QStringLiteral("the measurement folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("interpolate"), QStringLiteral("interpolate between samples")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  addDatabaseOption(parser);
  if (parseOrHelp(parser, arguments, kIdentifyUsage)) return kSuccess;
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("identify: expected one plan folder, got %1 arguments").arg(words.size())};
  const auto started = std::chrono::system_clock::now();
  const Plan plan = readPlan(words.front(), true);
  const QString measured = parser.isSet(QStringLiteral("measured")) ? parser.value(QStringLiteral("measured")) : words.front();
  if (!QFileInfo(measured).isDir()) throw InputError(QStringLiteral("--measured"), QStringLiteral("no folder '%1'").arg(measured));
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const bool interpolate = parser.isSet(QStringLiteral("interpolate"));

  if (interpolate && p.design == Design::shifted && p.derivatives == DerivativeSource::finite_difference)
    writeErr(QStringLiteral("koopinv: warning: --interpolate: the finite-difference rows are taken on samples one simulation step "
                            "apart; interpolated between coarser records they carry the interpolation's error, divided by step^k\n"));
  refuseUnexpectedMeasurements(plan, measured);

  // Every file is read and checked before anything is stored; the repetitions are averaged and
  // K fitted by the same code as koopinv run's (core/identification.h, core/study.h).
  // The files are read and parsed on every core; the readings, and the sum over m, are the
  // same bytes in the same order whatever the threads.
  QJsonArray files;
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  WorkPool pool(threads);
  const std::vector<Eigen::MatrixXd> readings = allMeasuredReadings(plan, measured, interpolate, files, &pool);
  const Eigen::MatrixXd O = averagedOutputs(p, p.repetitions, [&](int m) { return readings[static_cast<std::size_t>(m)]; });

  const CaseSpec& spec = plan.spec;
  CaseResult result;
  result.label = spec.label;
  result.caseLabel = spec.label;
  result.method = Method::koopman;
  result.design = spec.identification.design;
  result.status = CaseStatus::identified;
  result.fit = identifyOperator(spec, p, O);
  result.experiments = p.repetitions * count;
  // The warnings the data alone can give (the plant is unknown here: no transient or G check).
  result.warnings =
      diagnoseIdentification(nullptr, trainingReference(spec), p, spec.identification.rankThreshold, O, result.fit).warnings;

  // Nothing was tracked: the stored study has the case's training alone.
  LoadedStudy identified = plan.study;
  identified.resolved = withoutTestReferences(plan.manifest[QStringLiteral("study")].toObject());
  identified.source = QStringLiteral("measured");
  RunResult computed{&identified, plan.study.study.seed, {result}, {0}, {0}, 0.0, started, std::chrono::system_clock::now()};
  computed.computeSeconds = std::chrono::duration<double>(computed.finished - computed.started).count();
  RunProvenance environment = currentProvenance();
  environment.command = commandLine(QStringLiteral("identify"), arguments);
  StoredRun run = storedRun(computed, environment);
  run.measurement = QJsonObject{{QStringLiteral("plan"), QFileInfo(words.front()).absoluteFilePath()},
                                {QStringLiteral("measured"), QFileInfo(measured).absoluteFilePath()},
                                {QStringLiteral("interpolated"), interpolate},
                                {QStringLiteral("manifest"), plan.manifest},
                                {QStringLiteral("files"), files}};
  RunDatabase database(databasePath(parser), RunDatabase::Access::create);
  const std::int64_t id64 = database.storeRun(run);
  writeErr(warningsText(computed));

  if (parser.isSet(QStringLiteral("json"))) {
    QJsonObject json = caseJson(result);
    json[QStringLiteral("run_id")] = static_cast<qint64>(id64);
    writeJson(json);
    return kSuccess;
  }
  const OperatorFit& fit = result.fit;
  writeOut(QStringLiteral("koopinv: identify: K from %1 measured file(s) (%2 experiment(s) x %3 repetition(s)); rank %4 of %5 "
                          "(threshold %6), residual %7%8\n  stored as run %9 in %10 (koopinv report %9 draws its diagnostics)\n")
               .arg(files.size())
               .arg(count)
               .arg(p.repetitions)
               .arg(fit.rank)
               .arg(fit.singularValues.size())
               .arg(fit.threshold)
               .arg(QString::number(fit.residual, 'g', 4),
                    fit.lambda > 0.0 ? QStringLiteral(", ridge lambda %1").arg(fit.lambda, 0, 'g', 4) : QString())
               .arg(id64)
               .arg(database.path()));
  return kSuccess;
}

}  // namespace koopinv::app
