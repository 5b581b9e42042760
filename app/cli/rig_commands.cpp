// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/rig_commands.h"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include <unistd.h>

#include <QCommandLineParser>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>

#include "app/cli/command_line.h"
#include "common/files.h"
#include "common/version.h"
#include "app/rig/csv_table.h"
#include "app/cli/exit_codes.h"
#include "common/json_text.h"
#include "app/store/run_database.h"
#include "app/run/run_output.h"
#include "app/study/study_file.h"
#include "core/differentiator.h"
#include "core/identification.h"
#include "core/koopman_operator.h"
#include "core/number_text.h"
#include "core/random_stream.h"
#include "core/regularisation.h"
#include "core/study.h"
#include "core/tracking.h"

namespace koopinv::app {
namespace {

const QString kManifest = QStringLiteral("manifest.json");
const QString kPlanFormat = QStringLiteral("koopinv experiment plan");
constexpr int kPlanFormatVersion = 1;
/// Times in a CSV match a grid time within this relative tolerance (17 significant digits
/// read back exactly; a hand-made file may carry a little round-off).
constexpr double kTimeTolerance = 1e-9;

/// t_k = k h, computed as k / (1 / h) when 1 / h is a whole number (0.01, 0.005, 0.25, ...): the
/// correctly rounded decimal time, so the files read 0.49 and not 0.49000000000000005.
double gridTime(Eigen::Index k, double step) {
  const double perSecond = std::round(1.0 / step);
  if (perSecond >= 1.0 && std::abs(perSecond * step - 1.0) < 1e-12) return static_cast<double>(k) / perSecond;
  return static_cast<double>(k) * step;
}

QString commandLine(const QString& command, const QStringList& arguments) {
  return (QStringList{QStringLiteral("koopinv"), command} + arguments.mid(1)).join(QLatin1Char(' '));
}

QString experimentFile(int e, int count) {
  const int width = std::max(2, static_cast<int>(QString::number(count).size()));
  return QStringLiteral("experiment-%1.csv").arg(e, width, 10, QLatin1Char('0'));
}

QString measuredFile(int e, int count, int repetition) {
  QString name = experimentFile(e, count);
  name.chop(4);
  return name + QStringLiteral(".rep-%1.csv").arg(repetition);
}

/// The one identifiable case of a study: --case LABEL, or the only koopman case.
std::size_t chooseCase(const LoadedStudy& loaded, const QCommandLineParser& parser) {
  const std::vector<CaseSpec>& cases = loaded.study.cases;
  if (loaded.resolved.contains(QStringLiteral("sweep")))
    throw InputError(QStringLiteral("study"), QStringLiteral("'%1' is a sweep of %2 cases; write the point you want to run on the plant as a case of its own")
                                                  .arg(QString::fromStdString(loaded.study.name))
                                                  .arg(cases.size()));
  QStringList koopman;
  for (const CaseSpec& c : cases)
    if (c.method == Method::koopman) koopman << QString::fromStdString(c.label);
  if (parser.isSet(QStringLiteral("case"))) {
    const QString label = parser.value(QStringLiteral("case"));
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (QString::fromStdString(cases[i].label) != label) continue;
      if (cases[i].method != Method::koopman)
        throw InputError(QStringLiteral("--case"), QStringLiteral("'%1' is the model-based baseline %2, which identifies nothing (koopman cases: %3)")
                                                       .arg(label, QString::fromUtf8(methodName(cases[i].method)), koopman.join(QStringLiteral(", "))));
      return i;
    }
    throw InputError(QStringLiteral("--case"), QStringLiteral("no case '%1' in '%2' (koopman cases: %3)")
                                                   .arg(label, QString::fromStdString(loaded.study.name), koopman.join(QStringLiteral(", "))));
  }
  if (koopman.size() != 1)
    throw InputError(QStringLiteral("--case"), QStringLiteral("'%1' has %2 koopman cases; choose one with --case LABEL (%3)")
                                                   .arg(QString::fromStdString(loaded.study.name))
                                                   .arg(koopman.size())
                                                   .arg(koopman.join(QStringLiteral(", "))));
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (cases[i].method == Method::koopman) return i;
  return 0;
}

/// The resolved study with only case `index`: what a plan, and a measured run, stand for.
QJsonObject singleCaseDocument(const LoadedStudy& loaded, std::size_t index) {
  QJsonObject document = loaded.resolved;
  document.insert(QStringLiteral("cases"), QJsonArray{loaded.resolved[QStringLiteral("cases")].toArray().at(static_cast<qsizetype>(index))});
  document.remove(QStringLiteral("seeds"));
  document.remove(QStringLiteral("store_series"));  // it may name the other cases
  document.insert(QStringLiteral("seed"), static_cast<qint64>(loaded.study.seed));
  return document;
}

/// What experiment e applies, in words.
QString experimentInput(const ExperimentPlan& plan, int e) {
  const OperatorShape& shape = plan.shape;
  if (plan.design == Design::shifted) {
    if (e == 0) return QStringLiteral("u = y_d(t), the training reference (the long experiment)");
    return QStringLiteral("u = y_d^(%1)(t), its derivative of order %1").arg(e);
  }
  if (e < 2 * shape.N) {
    const int d = shape.shiftOf(e);
    if (d == 0) return QStringLiteral("u = phi_%1(t) = y_d(t)").arg(e + 1);
    return QStringLiteral("u = phi_%1(t) = y_d(t %2 %3 dt)").arg(e + 1).arg(d < 0 ? QStringLiteral("+") : QStringLiteral("-")).arg(std::abs(d));
  }
  return QStringLiteral("u = phi_%1(t) = y_d^(%2)(t)").arg(e + 1).arg(e - 2 * shape.N + 1);
}

QJsonArray times(const std::vector<Eigen::Index>& steps, double step) {
  QJsonArray array;
  for (const Eigen::Index k : steps) array.append(gridTime(k, step));
  return array;
}

// ---- The plan on disk

struct Plan {
  QString directory;
  QJsonObject manifest;
  LoadedStudy study;
  CaseSpec spec;
  ExperimentPlan experiments;
  QStringList files;  ///< the experiment files, in order
};

/// Reads DIR/manifest.json and checks it against the study it carries; with `checkFiles` also
/// the experiment files against their SHA-256.
Plan readPlan(const QString& directory, bool checkFiles) {
  Plan plan;
  plan.directory = directory;
  const QString path = QDir(directory).filePath(kManifest);
  if (!QFileInfo::exists(path))
    throw InputError(path, QStringLiteral("no experiment plan here: expected the manifest.json that koopinv design writes"));
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(readWholeFile(path), &error);
  if (error.error != QJsonParseError::NoError || !document.isObject())
    throw InputError(path, QStringLiteral("not valid JSON (%1)").arg(error.errorString()));
  plan.manifest = document.object();
  if (plan.manifest[QStringLiteral("format")].toString() != kPlanFormat ||
      plan.manifest[QStringLiteral("format_version")].toInt() != kPlanFormatVersion)
    throw InputError(path, QStringLiteral("expected format \"%1\" version %2, got %3 version %4")
                               .arg(kPlanFormat)
                               .arg(kPlanFormatVersion)
                               .arg(compactJson(plan.manifest[QStringLiteral("format")]), compactJson(plan.manifest[QStringLiteral("format_version")])));
  plan.study = parseStudy(QJsonDocument(plan.manifest[QStringLiteral("study")].toObject()).toJson(), path + QStringLiteral(" (study)"));
  if (plan.study.study.cases.size() != 1) throw InputError(path, QStringLiteral("expected a study of one case"));
  plan.spec = plan.study.study.cases.front();
  plan.experiments = experimentPlan(plan.spec);
  if (times(readingSteps(plan.experiments), plan.experiments.step) != plan.manifest[QStringLiteral("reading_times")].toArray())
    throw InputError(path, QStringLiteral("reading_times do not match its study: the manifest was edited"));
  const QJsonArray files = plan.manifest[QStringLiteral("experiments")].toArray();
  if (files.size() != plan.experiments.experiments())
    throw InputError(path, QStringLiteral("expected %1 experiments for its study, got %2").arg(plan.experiments.experiments()).arg(files.size()));
  for (const QJsonValue& entry : files) {
    const QString file = entry[QStringLiteral("file")].toString();
    plan.files << file;
    if (!checkFiles) continue;
    const QString filePath = QDir(directory).filePath(file);
    if (!QFileInfo::exists(filePath)) throw InputError(filePath, QStringLiteral("missing: the plan lists it in manifest.json"));
    const QString hash = sha256Hex(readWholeFile(filePath));
    if (hash != entry[QStringLiteral("sha256")].toString())
      throw InputError(filePath, QStringLiteral("its SHA-256 is %1, the manifest says %2: the experiment was changed after it was designed")
                                     .arg(hash, entry[QStringLiteral("sha256")].toString()));
  }
  return plan;
}

/// The values of `table`'s column `name` at the grid times k step (k in `steps`), exactly or,
/// when `interpolate`, linearly between samples.
Eigen::RowVectorXd valuesAt(const CsvTable& table, const QString& name, const std::vector<Eigen::Index>& steps,
                            double step, bool interpolate) {
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  const std::vector<double>& y = table.column(name);
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(QStringLiteral("%1:%2").arg(table.path).arg(table.lines[i]),
                       QStringLiteral("expected times increasing, got t = %1 after %2")
                           .arg(QString::fromStdString(numberText(t[i])), QString::fromStdString(numberText(t[i - 1]))));
  Eigen::RowVectorXd values(static_cast<Eigen::Index>(steps.size()));
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double time = gridTime(steps[i], step);
    const double tolerance = kTimeTolerance * std::max(1.0, std::abs(time));
    const auto upper = std::lower_bound(t.begin(), t.end(), time - tolerance);
    const std::size_t at = static_cast<std::size_t>(upper - t.begin());
    if (at < t.size() && std::abs(t[at] - time) <= tolerance) {
      values(static_cast<Eigen::Index>(i)) = y[at];
      continue;
    }
    const QString covered = QStringLiteral("the file covers [%1, %2]")
                                .arg(QString::fromStdString(numberText(t.front())), QString::fromStdString(numberText(t.back())));
    if (at == 0 || at == t.size())
      throw InputError(table.path, QStringLiteral("no sample at t = %1, which the identification reads (%2; the plan reads from %3 to %4)")
                                       .arg(QString::fromStdString(numberText(time)), covered,
                                            QString::fromStdString(numberText(gridTime(steps.front(), step))),
                                            QString::fromStdString(numberText(gridTime(steps.back(), step)))));
    if (!interpolate)
      throw InputError(table.path, QStringLiteral("no sample at t = %1, which the identification reads (the nearest are t = %2 and %3); "
                                                  "record on the plan's grid, or pass --interpolate to interpolate linearly")
                                       .arg(QString::fromStdString(numberText(time)), QString::fromStdString(numberText(t[at - 1])),
                                            QString::fromStdString(numberText(t[at]))));
    const double weight = (time - t[at - 1]) / (t[at] - t[at - 1]);
    values(static_cast<Eigen::Index>(i)) = y[at - 1] + weight * (y[at] - y[at - 1]);
  }
  return values;
}

// ---- design

const QString kDesignUsage = QStringLiteral(
    "Usage: koopinv design STUDY --out DIR [--case LABEL]\n"
    "\n"
    "Writes the identification experiments of the study's case for a real plant: one CSV per\n"
    "experiment (columns t,u on the study's grid), manifest.json (the study, N, dt, r, the design,\n"
    "the sample and reading times, the files and their SHA-256) and PLAN.txt (what to apply and\n"
    "what to record). DIR must be new or empty. --case chooses the case of a study with several.\n");

QString planText(const Plan& plan, const QString& label, const QStringList& files) {
  const ExperimentPlan& p = plan.experiments;
  const OperatorShape& shape = p.shape;
  const double duration = gridTime(p.lastStep(), p.step);
  const std::vector<Eigen::Index> read = readingSteps(p);
  const auto num = [](double x) { return QString::fromStdString(numberText(x)); };
  QString text;
  text += QStringLiteral("Experiment plan: study %1, case %2; designed by %3.\n\n")
              .arg(QString::fromStdString(plan.study.study.name), label, softwareName());
  text += QStringLiteral("The operator u = <K, Phi> has N = %1 shifts each way, dt = %2 s and relative degree r = %3:\n"
                         "K has %4 entries.\n")
              .arg(shape.N).arg(num(shape.dt)).arg(shape.r).arg(shape.size());
  if (p.design == Design::per_basis)
    text += QStringLiteral("Design per-basis: one experiment per basis function, %1 experiments.\n").arg(p.experiments());
  else
    text += QStringLiteral("Design shifted: one long experiment driven by the training reference%1, %2 experiment(s).\n"
                           "The plant must have settled from its start by t = %3 s (identification.settle).\n")
                .arg(p.derivatives == DerivativeSource::experiments ? QStringLiteral(" and one per derivative") : QString())
                .arg(p.experiments())
                .arg(num(plan.spec.identification.settle));
  text += QStringLiteral("\nWhat to apply\n"
                         "  Each file %1 lists the input u at the times t (seconds), every %2 s from t = 0 to\n"
                         "  t = %3. Start every experiment from the same state of rest, apply u as listed,\n"
                         "  interpolated %4 between the samples (the hold koopinv simulates: simulation.identify_with\n"
                         "  = %5), and record the output y.\n")
              .arg(files.size() > 1 ? files.front() + QStringLiteral(" .. ") + files.back() : files.front())
              .arg(num(p.step))
              .arg(num(duration))
              .arg(p.hold == Hold::foh ? QStringLiteral("linearly") : QStringLiteral("as held steps"))
              .arg(QString::fromUtf8(holdName(p.hold)));
  text += QStringLiteral("  Repeat every experiment M = %1 time(s); koopinv averages the repetitions (Theorem 2).\n")
              .arg(p.repetitions);
  text += QStringLiteral("\nWhat to record\n"
                         "  For experiment NN and repetition m = 1..%1, a file experiment-NN.rep-m.csv with the\n"
                         "  header t,y and one line per sample, t in seconds from the start of that experiment.\n"
                         "  koopinv reads y at %2 times from t = %3 to %4 (reading_times in manifest.json): record\n"
                         "  on the grid of %5 s, or at least at those times (koopinv identify --interpolate\n"
                         "  interpolates linearly between samples that miss them).\n"
                         "  Numbers with a decimal point (0.5, not 0,5), comma-separated, no empty cells.\n")
              .arg(p.repetitions)
              .arg(read.size())
              .arg(num(gridTime(read.front(), p.step)), num(gridTime(read.back(), p.step)), num(p.step));
  text += QStringLiteral("\nThen\n"
                         "  koopinv identify %1 --measured MEASURED_DIR\n"
                         "  koopinv feedforward RUN_ID --reference REF -o u.csv\n").arg(plan.directory);
  return text;
}

int design(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the plan folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kDesignUsage);
    return kSuccess;
  }
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("design: expected one study, got %1 arguments").arg(words.size())};
  if (!parser.isSet(QStringLiteral("out"))) throw UsageError{QStringLiteral("design: expected --out DIR, the folder of the plan")};
  const QString out = parser.value(QStringLiteral("out"));
  const LoadedStudy loaded = loadStudy(words.front());
  for (const std::string& warning : loaded.warnings)
    writeErr(QStringLiteral("koopinv: warning: %1: %2\n").arg(QString::fromStdString(loaded.study.name), QString::fromStdString(warning)));
  const std::size_t index = chooseCase(loaded, parser);
  const CaseSpec& spec = loaded.study.cases[index];
  const ExperimentPlan plan = experimentPlan(spec);
  const Eigen::MatrixXd inputs = experimentInputs(trainingReference(spec), plan);

  // The plan's study must read back to the same case, or simulate-rig and identify could not use it.
  parseStudy(QJsonDocument(singleCaseDocument(loaded, index)).toJson(), QStringLiteral("the plan's study"));
  FolderWriter folder(out, QStringLiteral("--out"));
  const int count = plan.experiments();
  std::vector<double> t(static_cast<std::size_t>(plan.lastStep() + 1));
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = gridTime(static_cast<Eigen::Index>(k), plan.step);
  QJsonArray experiments;
  QStringList files;
  for (int e = 0; e < count; ++e) {
    std::vector<double> u(t.size());
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = inputs(e, static_cast<Eigen::Index>(k));
    const QByteArray bytes = csvText({QStringLiteral("t"), QStringLiteral("u")}, {t, u});
    const QString file = experimentFile(e + 1, count);
    folder.write(file, bytes);
    files << file;
    experiments.append(QJsonObject{{QStringLiteral("file"), file},
                                   {QStringLiteral("sha256"), sha256Hex(bytes)},
                                   {QStringLiteral("input"), experimentInput(plan, e)},
                                   {QStringLiteral("rows"), static_cast<qint64>(t.size())}});
  }
  const OperatorShape& shape = plan.shape;
  const QJsonObject manifest{
      {QStringLiteral("format"), kPlanFormat},
      {QStringLiteral("format_version"), kPlanFormatVersion},
      {QStringLiteral("koopinv"), softwareName()},
      {QStringLiteral("study"), singleCaseDocument(loaded, index)},
      {QStringLiteral("case"), QString::fromStdString(spec.label)},
      {QStringLiteral("N"), shape.N},
      {QStringLiteral("dt"), shape.dt},
      {QStringLiteral("r"), shape.r},
      {QStringLiteral("step"), plan.step},
      {QStringLiteral("hold"), QString::fromUtf8(holdName(plan.hold))},
      {QStringLiteral("design"), QString::fromUtf8(designName(plan.design))},
      {QStringLiteral("derivatives"), QString::fromUtf8(derivativeSourceName(plan.derivatives))},
      {QStringLiteral("repetitions"), plan.repetitions},
      {QStringLiteral("duration"), gridTime(plan.lastStep(), plan.step)},
      {QStringLiteral("sample_times"), times(plan.sampleSteps, plan.step)},
      {QStringLiteral("reading_times"), times(readingSteps(plan), plan.step)},
      {QStringLiteral("experiments"), experiments},
      {QStringLiteral("measured"), QJsonObject{{QStringLiteral("pattern"), QStringLiteral("experiment-NN.rep-M.csv")},
                                               {QStringLiteral("columns"), QJsonArray{QStringLiteral("t"), QStringLiteral("y")}},
                                               {QStringLiteral("repetitions"), plan.repetitions}}}};
  folder.write(kManifest, QJsonDocument(manifest).toJson(QJsonDocument::Indented));
  Plan described;
  described.directory = out;
  described.study = loaded;
  described.spec = spec;
  described.experiments = plan;
  folder.write(QStringLiteral("PLAN.txt"), planText(described, QString::fromStdString(spec.label), files).toUtf8());
  folder.commit();
  writeOut(QStringLiteral("koopinv: design: %1 experiment(s) x %2 repetition(s) of %3 s each in %4 (read PLAN.txt)\n")
               .arg(count)
               .arg(plan.repetitions)
               .arg(QString::fromStdString(numberText(gridTime(plan.lastStep(), plan.step))), out));
  return kSuccess;
}

// ---- simulate-rig

const QString kSimulateRigUsage = QStringLiteral(
    "Usage: koopinv simulate-rig STUDY PLAN_DIR --out DIR [--seed N] [--case LABEL]\n"
    "       koopinv simulate-rig STUDY --apply u.csv -o y.csv [--seed N] [--case LABEL]\n"
    "\n"
    "Plays the part of the rig with the study's plant and disturbances. The first form applies\n"
    "the plan's experiments and writes the measured files experiment-NN.rep-M.csv (t,y) into DIR,\n"
    "drawing the random streams `koopinv run` draws for the same seed. The second applies an\n"
    "input (t,u on the study's grid, e.g. from koopinv feedforward) from rest with the tracking\n"
    "disturbance and writes t,y,y_clean.\n");

/// The grid index of each time of `t`, which must be uniform with `step` from any start.
std::vector<double> checkedGrid(const CsvTable& table, double step, const QString& whose = QStringLiteral("simulation.step")) {
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double expected = t.front() + static_cast<double>(k) * step;
    if (std::abs(t[k] - expected) > kTimeTolerance * std::max(1.0, std::abs(expected)))
      throw InputError(QStringLiteral("%1:%2").arg(table.path).arg(table.lines[k]),
                       QStringLiteral("expected t = %1 (a uniform grid of %2 = %3 s), got %4")
                           .arg(QString::fromStdString(numberText(expected)), whose, QString::fromStdString(numberText(step)),
                                QString::fromStdString(numberText(t[k]))));
  }
  return t;
}

std::uint64_t seedOf(const QCommandLineParser& parser, const LoadedStudy& loaded) {
  if (!parser.isSet(QStringLiteral("seed"))) return loaded.study.seed;
  return parseSeed(parser.value(QStringLiteral("seed")), QStringLiteral("--seed"));
}

int applyInput(const QCommandLineParser& parser, const LoadedStudy& loaded, const CaseSpec& spec) {
  if (!parser.isSet(QStringLiteral("o"))) throw UsageError{QStringLiteral("simulate-rig --apply: expected -o FILE for the output")};
  const CsvTable table = readCsv(parser.value(QStringLiteral("apply")), {QStringLiteral("t"), QStringLiteral("u")});
  const std::vector<double> t = checkedGrid(table, spec.simulation.step);
  const std::vector<double>& uColumn = table.column(QStringLiteral("u"));
  const Eigen::RowVectorXd u = Eigen::Map<const Eigen::RowVectorXd>(uColumn.data(), static_cast<Eigen::Index>(uColumn.size()));
  BatchRequest request;
  const Eigen::MatrixXd inputs = u;
  request.inputs = &inputs;
  request.steps = inputs.cols() - 1;
  for (Eigen::Index k = 0; k <= request.steps; ++k) request.recordAt.push_back(k);
  request.disturbance = spec.tracking.disturbance;
  request.streams = {streamKey(seedOf(parser, loaded), Phase::tracking, 0, 0)};
  request.divergenceBound = std::numeric_limits<double>::infinity();
  const Discretisation disc = discretise(spec.plant, spec.simulation.step, spec.simulation.trackWith);
  const BatchResult result = simulateBatch(spec.plant, disc, request);
  for (Eigen::Index k = 0; k < result.clean.cols(); ++k)
    if (!std::isfinite(result.measured(0, k)) || !std::isfinite(result.clean(0, k)))
      throw InputError(table.path, QStringLiteral("the plant's output is not finite from t = %1 on: the input drives it beyond a double; nothing was written")
                                       .arg(QString::fromStdString(numberText(t[static_cast<std::size_t>(k)]))));
  std::vector<double> y(t.size()), clean(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    y[k] = result.measured(0, static_cast<Eigen::Index>(k));
    clean[k] = result.clean(0, static_cast<Eigen::Index>(k));
  }
  writeWholeFile(parser.value(QStringLiteral("o")), csvText({QStringLiteral("t"), QStringLiteral("y"), QStringLiteral("y_clean")}, {t, y, clean}), QStringLiteral("-o"));
  writeOut(QStringLiteral("koopinv: simulate-rig: applied %1 samples from t = %2 to %3 (from rest); output in %4\n")
               .arg(t.size())
               .arg(QString::fromStdString(numberText(t.front())), QString::fromStdString(numberText(t.back())), parser.value(QStringLiteral("o"))));
  return kSuccess;
}

int simulateRig(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the measurement folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("seed"), QStringLiteral("seed"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("apply"), QStringLiteral("an input to apply"), QStringLiteral("FILE")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")}, QStringLiteral("the output file of --apply"), QStringLiteral("FILE")});
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kSimulateRigUsage);
    return kSuccess;
  }
  const QStringList words = parser.positionalArguments();
  const bool apply = parser.isSet(QStringLiteral("apply"));
  if (words.size() != (apply ? 1 : 2))
    throw UsageError{apply ? QStringLiteral("simulate-rig --apply: expected one study, got %1 arguments").arg(words.size())
                           : QStringLiteral("simulate-rig: expected a study and a plan folder, got %1 arguments").arg(words.size())};
  const LoadedStudy loaded = loadStudy(words.front());
  if (apply && parser.isSet(QStringLiteral("out")))
    throw UsageError{QStringLiteral("simulate-rig --apply: writes one file, -o FILE; --out is for a plan's measurements")};
  if (!apply && parser.isSet(QStringLiteral("o")))
    throw UsageError{QStringLiteral("simulate-rig: -o FILE goes with --apply; a plan's measurements go to --out DIR")};
  if (apply) return applyInput(parser, loaded, loaded.study.cases[chooseCase(loaded, parser)]);
  if (!parser.isSet(QStringLiteral("out"))) throw UsageError{QStringLiteral("simulate-rig: expected --out DIR for the measured files")};

  const Plan plan = readPlan(words[1], true);
  // The plan names its case; the study must hold the same case, unchanged.
  const QString planned = plan.manifest[QStringLiteral("case")].toString();
  if (parser.isSet(QStringLiteral("case")) && parser.value(QStringLiteral("case")) != planned)
    throw InputError(QStringLiteral("--case"), QStringLiteral("the plan in %1 was designed for case '%2', got '%3'")
                                                   .arg(words[1], planned, parser.value(QStringLiteral("case"))));
  QCommandLineParser named;
  named.addOption({QStringLiteral("case"), QString(), QStringLiteral("LABEL")});
  named.parse({QStringLiteral("koopinv"), QStringLiteral("--case"), planned});
  if (singleCaseDocument(loaded, chooseCase(loaded, named)) != plan.manifest[QStringLiteral("study")].toObject())
    throw InputError(QDir(words[1]).filePath(kManifest),
                     QStringLiteral("the plan was designed for another version of case '%1' (its study differs from %2's): design it again")
                         .arg(planned, words.front()));
  const CaseSpec& spec = plan.spec;
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  Eigen::MatrixXd inputs(count, p.lastStep() + 1);
  for (int e = 0; e < count; ++e) {
    const CsvTable table = readCsv(QDir(words[1]).filePath(plan.files[e]), {QStringLiteral("t"), QStringLiteral("u")});
    if (static_cast<Eigen::Index>(table.rows()) != inputs.cols())
      throw InputError(table.path, QStringLiteral("expected %1 rows, got %2").arg(inputs.cols()).arg(table.rows()));
    const std::vector<double>& u = table.column(QStringLiteral("u"));
    for (Eigen::Index k = 0; k < inputs.cols(); ++k) inputs(e, k) = u[static_cast<std::size_t>(k)];
  }
  const std::uint64_t seed = seedOf(parser, plan.study);
  const Discretisation disc = discretise(spec.plant, p.step, p.hold);
  std::vector<Eigen::Index> every(static_cast<std::size_t>(p.lastStep() + 1));
  for (std::size_t k = 0; k < every.size(); ++k) every[k] = static_cast<Eigen::Index>(k);
  std::vector<double> t(every.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = gridTime(static_cast<Eigen::Index>(k), p.step);

  FolderWriter folder(parser.value(QStringLiteral("out")), QStringLiteral("--out"));
  for (int m = 0; m < p.repetitions; ++m) {
    const Eigen::MatrixXd y = simulateReadings(spec.plant, disc, inputs, p, seed, m, every);
    for (int e = 0; e < count; ++e) {
      std::vector<double> row(t.size());
      for (std::size_t k = 0; k < row.size(); ++k) row[k] = y(e, static_cast<Eigen::Index>(k));
      folder.write(measuredFile(e + 1, count, m + 1), csvText({QStringLiteral("t"), QStringLiteral("y")}, {t, row}));
    }
  }
  folder.commit();
  writeOut(QStringLiteral("koopinv: simulate-rig: %1 experiment(s) x %2 repetition(s) measured on the plant of %3 (seed %4) in %5\n")
               .arg(count)
               .arg(p.repetitions)
               .arg(words.front())
               .arg(seed)
               .arg(parser.value(QStringLiteral("out"))));
  return kSuccess;
}

// ---- identify

const QString kIdentifyUsage = QStringLiteral(
    "Usage: koopinv identify PLAN_DIR [--measured DIR] [--interpolate] [--db PATH] [--json]\n"
    "\n"
    "Identifies K from measured outputs: reads experiment-NN.rep-M.csv (t,y) for every experiment\n"
    "and repetition of the plan from DIR (default: PLAN_DIR), checks the plan's files against their\n"
    "SHA-256, reads y at the plan's reading times (exactly, or with --interpolate linearly),\n"
    "averages the repetitions (Theorem 2) and fits K^T = O_d O^+ (Eq. (29)) with the study's\n"
    "settings. The run is stored with source \"measured\", the manifest and the files' hashes.\n");

int identify(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("measured"), QStringLiteral("the measurement folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("interpolate"), QStringLiteral("interpolate between samples")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  addDatabaseOption(parser);
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kIdentifyUsage);
    return kSuccess;
  }
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("identify: expected one plan folder, got %1 arguments").arg(words.size())};
  const auto started = std::chrono::system_clock::now();
  const Plan plan = readPlan(words.front(), true);
  const QString measured = parser.isSet(QStringLiteral("measured")) ? parser.value(QStringLiteral("measured")) : words.front();
  if (!QFileInfo(measured).isDir()) throw InputError(QStringLiteral("--measured"), QStringLiteral("no folder '%1'").arg(measured));
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const std::vector<Eigen::Index> read = readingSteps(p);

  if (parser.isSet(QStringLiteral("interpolate")) && p.design == Design::shifted && p.derivatives == DerivativeSource::finite_difference)
    writeErr(QStringLiteral("koopinv: warning: --interpolate: the finite-difference rows are taken on samples one simulation step "
                            "apart; interpolated between coarser records they carry the interpolation's error, divided by step^k\n"));

  // A measurement the plan does not ask for would be silently dropped: refuse it.
  QStringList expected;
  for (int m = 1; m <= p.repetitions; ++m)
    for (int e = 1; e <= count; ++e) expected << measuredFile(e, count, m);
  for (const QString& found : QDir(measured).entryList({QStringLiteral("experiment-*.rep-*.csv")}, QDir::Files, QDir::Name))
    if (!expected.contains(found))
      throw InputError(QDir(measured).filePath(found),
                       QStringLiteral("not in the plan (%1 experiment(s) x %2 repetition(s)): koopinv would ignore it; remove it, "
                                      "or design the plan with the repetitions you recorded")
                           .arg(count)
                           .arg(p.repetitions));

  // Every file is read and checked before anything is stored.
  QJsonArray files;
  Eigen::MatrixXd O;
  for (int m = 1; m <= p.repetitions; ++m) {
    Eigen::MatrixXd readings(count, static_cast<Eigen::Index>(read.size()));
    for (int e = 1; e <= count; ++e) {
      const QString path = QDir(measured).filePath(measuredFile(e, count, m));
      if (!QFileInfo::exists(path))
        throw InputError(path, QStringLiteral("missing: expected the measured output of experiment %1 (%2), repetition %3 of %4")
                                   .arg(e)
                                   .arg(plan.files[e - 1])
                                   .arg(m)
                                   .arg(p.repetitions));
      const QByteArray bytes = readWholeFile(path);
      const CsvTable table = parseCsv(bytes, path, {QStringLiteral("t"), QStringLiteral("y")});
      readings.row(e - 1) = valuesAt(table, QStringLiteral("y"), read, p.step, parser.isSet(QStringLiteral("interpolate")));
      files.append(QJsonObject{{QStringLiteral("file"), QFileInfo(path).fileName()}, {QStringLiteral("sha256"), sha256Hex(bytes)}});
    }
    const Eigen::MatrixXd repetition = assembleOutputs(p, readings);
    if (m == 1) {
      O = repetition;
    } else {
      O += repetition;
    }
  }
  if (p.repetitions > 1) O /= static_cast<double>(p.repetitions);  // Theorem 2: the Monte Carlo mean

  const CaseSpec& spec = plan.spec;
  const Reference& training = trainingReference(spec);
  Eigen::RowVectorXd Od(static_cast<Eigen::Index>(p.sampleSteps.size()));
  for (Eigen::Index j = 0; j < Od.size(); ++j)  // Eq. (27)
    Od(j) = referenceValue(training, static_cast<double>(p.sampleSteps[static_cast<std::size_t>(j)]) * p.step, 0);
  const IdentificationSpec& id = spec.identification;
  CaseResult result;
  result.label = spec.label;
  result.caseLabel = spec.label;
  result.method = Method::koopman;
  result.design = id.design;
  result.status = CaseStatus::identified;
  result.fit = id.regularisation.ridge ? ridgeFit(O, Od, id.rankThreshold, id.regularisation)
                                       : fitOperator(O, Od, id.rankThreshold);
  result.experiments = p.repetitions * count;

  StoredRun run;
  QJsonObject document = plan.manifest[QStringLiteral("study")].toObject();
  // Nothing was tracked: the stored study has the case's training alone.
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
  run.study = QString::fromStdString(plan.study.study.name);
  run.document = document;
  run.source = QStringLiteral("measured");
  run.seed = plan.study.study.seed;
  run.measurement = QJsonObject{{QStringLiteral("plan"), QFileInfo(words.front()).absoluteFilePath()},
                                {QStringLiteral("measured"), QFileInfo(measured).absoluteFilePath()},
                                {QStringLiteral("interpolated"), parser.isSet(QStringLiteral("interpolate"))},
                                {QStringLiteral("manifest"), plan.manifest},
                                {QStringLiteral("files"), files}};
  QJsonObject overrides = only;
  overrides.remove(QStringLiteral("label"));
  run.cases.push_back({overrides, result});
  run.provenance = currentProvenance();
  const auto finished = std::chrono::system_clock::now();
  run.provenance.started = utcTime(started);
  run.provenance.finished = utcTime(finished);
  run.provenance.wallSeconds = std::chrono::duration<double>(finished - started).count();
  run.provenance.computeSeconds = run.provenance.wallSeconds;
  run.provenance.command = commandLine(QStringLiteral("identify"), arguments);
  RunDatabase database(databasePath(parser), RunDatabase::Access::create);
  const std::int64_t id64 = database.storeRun(run);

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

// ---- feedforward

const QString kFeedforwardUsage = QStringLiteral(
    "Usage: koopinv feedforward RUN_ID --reference REF -o u.csv [--case LABEL] [--span A,B] [--db PATH]\n"
    "\n"
    "Writes the input u = <K, Phi> (Eq. (9)) of a stored run's K for a desired trajectory. REF is\n"
    "a reference object as in a study file (.json; on [A, B], default [0, tracking.horizon]) or a\n"
    "CSV of t,y_d on a uniform grid with optional derivative columns y_d1..y_dr (when absent, a\n"
    "Savitzky-Golay differentiator estimates them, with a warning). u starts (N - 1) dt before\n"
    "the trajectory starts to move (the preview); outside a CSV's range y_d is held at its first\n"
    "and last values.\n");

/// The trajectory to track on a uniform grid: y_d and its derivatives 1..r at t_k = first + k h.
struct Trajectory {
  double first = 0.0, step = 0.0;
  std::vector<double> times;  ///< the file's own times
  Eigen::MatrixXd values;  ///< (r + 1) x n
  double moves = 0.0;      ///< when it starts to move
};

/// The first grid time at which y_d leaves its first value.
double firstMove(const Eigen::RowVectorXd& y, double first, double step) {
  for (Eigen::Index k = 1; k < y.size(); ++k)
    if (y(k) != y(0)) return first + static_cast<double>(k - 1) * step;
  return first + static_cast<double>(y.size() - 1) * step;
}

Trajectory csvTrajectory(const QString& path, int r, double dt) {
  QStringList derivatives;
  for (int i = 1; i <= r; ++i) derivatives << QStringLiteral("y_d%1").arg(i);
  const CsvTable table = readCsv(path, {QStringLiteral("t"), QStringLiteral("y_d")}, derivatives);
  if (table.rows() < 2) throw InputError(path, QStringLiteral("expected at least two samples of y_d, got %1").arg(table.rows()));
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  Trajectory trajectory;
  trajectory.first = t.front();
  trajectory.step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(t[1] > t[0]))
    throw InputError(QStringLiteral("%1:%2").arg(path).arg(table.lines[1]),
                     QStringLiteral("expected times increasing, got t = %1 after %2")
                         .arg(QString::fromStdString(numberText(t[1])), QString::fromStdString(numberText(t[0]))));
  checkedGrid(table, trajectory.step, QStringLiteral("the file's step"));
  if (wholeSteps(dt, trajectory.step) < 1)
    throw InputError(path, QStringLiteral("expected a time step that divides dt = %1 (the operator's shift), got %2")
                               .arg(QString::fromStdString(numberText(dt)), QString::fromStdString(numberText(trajectory.step))));
  trajectory.times = t;
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  const std::vector<double>& yd = table.column(QStringLiteral("y_d"));
  const Eigen::RowVectorXd y = Eigen::Map<const Eigen::RowVectorXd>(yd.data(), n);
  QStringList missing;
  for (const QString& name : derivatives)
    if (!table.has(name)) missing << name;
  if (missing.isEmpty()) {
    trajectory.values.resize(r + 1, n);
    trajectory.values.row(0) = y;
    for (int i = 1; i <= r; ++i) {
      const std::vector<double>& column = table.column(derivatives[i - 1]);
      trajectory.values.row(i) = Eigen::Map<const Eigen::RowVectorXd>(column.data(), n);
    }
  } else {
    if (missing.size() != derivatives.size())
      throw InputError(QStringLiteral("%1:1").arg(path), QStringLiteral("expected all of the derivative columns %1 or none, got %2 without %3")
                                                         .arg(derivatives.join(QLatin1Char(',')), table.header.join(QLatin1Char(',')), missing.join(QLatin1Char(','))));
    const int degree = std::max(3, r + 1);
    const int halfWidth = degree + 2;
    trajectory.values = smoothedDerivatives(y, trajectory.step, r, degree, halfWidth);
    writeErr(QStringLiteral("koopinv: warning: %1: no derivative columns %2: the derivatives of y_d are estimated by a Savitzky-Golay "
                            "differentiator (a polynomial of degree %3 fitted over %4 samples, %5 s); give the columns for exact ones\n")
                 .arg(path, derivatives.join(QLatin1Char(',')))
                 .arg(degree)
                 .arg(2 * halfWidth + 1)
                 .arg(QString::fromStdString(numberText(2 * halfWidth * trajectory.step))));
  }
  trajectory.moves = firstMove(y, trajectory.first, trajectory.step);
  return trajectory;
}

int feedforward(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("reference"), QStringLiteral("the desired trajectory"), QStringLiteral("REF")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")}, QStringLiteral("the input file"), QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("span"), QStringLiteral("the time span of a JSON reference"), QStringLiteral("A,B")});
  addDatabaseOption(parser);
  parser.addOption({{QStringLiteral("h"), QStringLiteral("help")}, QStringLiteral("help")});
  parseOrThrow(parser, arguments);
  if (parser.isSet(QStringLiteral("help"))) {
    writeOut(kFeedforwardUsage);
    return kSuccess;
  }
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("feedforward: expected one run id, got %1 arguments").arg(words.size())};
  if (!parser.isSet(QStringLiteral("reference"))) throw UsageError{QStringLiteral("feedforward: expected --reference REF (a .json reference or a .csv of t,y_d)")};
  if (!parser.isSet(QStringLiteral("o"))) throw UsageError{QStringLiteral("feedforward: expected -o FILE for the input")};
  const std::int64_t id = positiveInteger(words.front(), QStringLiteral("feedforward"));
  RunDatabase database(databasePath(parser), RunDatabase::Access::existing);
  const StoredRun run = database.loadRun(id, false);

  // The entry whose K is used: --case, or the run's one koopman case.
  const StoredCase* chosen = nullptr;
  QStringList koopman;
  for (const StoredCase& c : run.cases) {
    if (c.result.method != Method::koopman) continue;
    const QString label = QString::fromStdString(c.result.caseLabel);
    if (!koopman.contains(label)) koopman << label;
    if (parser.isSet(QStringLiteral("case")) ? (label == parser.value(QStringLiteral("case")) ||
                                                QString::fromStdString(c.result.label) == parser.value(QStringLiteral("case")))
                                             : chosen == nullptr)
      if (chosen == nullptr) chosen = &c;
  }
  if (parser.isSet(QStringLiteral("case")) && chosen == nullptr)
    throw InputError(QStringLiteral("--case"), QStringLiteral("no koopman case '%1' in run %2 (its koopman cases: %3)")
                                                   .arg(parser.value(QStringLiteral("case")))
                                                   .arg(id)
                                                   .arg(koopman.join(QStringLiteral(", "))));
  if (koopman.isEmpty())
    throw InputError(QStringLiteral("run %1").arg(id), QStringLiteral("has no identified operator (its cases are model-based baselines)"));
  if (!parser.isSet(QStringLiteral("case")) && koopman.size() != 1)
    throw InputError(QStringLiteral("--case"), QStringLiteral("run %1 has %2 identified operators; choose one with --case LABEL (%3)")
                                                   .arg(id)
                                                   .arg(koopman.size())
                                                   .arg(koopman.join(QStringLiteral(", "))));
  const LoadedStudy stored = parseStudy(QJsonDocument(run.document).toJson(), QStringLiteral("run %1").arg(id));
  const CaseSpec* spec = nullptr;
  for (const CaseSpec& c : stored.study.cases)
    if (c.label == chosen->result.caseLabel) spec = &c;
  if (spec == nullptr) throw InputError(QStringLiteral("run %1").arg(id), QStringLiteral("the stored study lacks the case of its K"));
  const OperatorShape shape{spec->op.N, spec->op.dt, spec->relativeDegree};
  const Eigen::VectorXd& K = chosen->result.fit.K;
  if (K.size() != shape.size())
    throw InputError(QStringLiteral("run %1").arg(id), QStringLiteral("K has %1 entries, its study's operator %2").arg(K.size()).arg(shape.size()));

  const QString reference = parser.value(QStringLiteral("reference"));
  std::vector<double> t, u;
  const double preview = (shape.N - 1) * shape.dt;
  if (reference.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive)) {
    if (parser.isSet(QStringLiteral("span"))) throw UsageError{QStringLiteral("--span: applies to a JSON reference; a CSV's span is its time range")};
    const Trajectory trajectory = csvTrajectory(reference, shape.r, shape.dt);
    const Eigen::Index dtSteps = wholeSteps(shape.dt, trajectory.step);
    const Eigen::Index n = trajectory.values.cols();
    const double last = trajectory.first + static_cast<double>(n - 1) * trajectory.step;
    // u starts (N - 1) dt before y_d moves, or where the CSV starts if that is earlier.
    const Eigen::Index lead = std::max<Eigen::Index>(
        0, static_cast<Eigen::Index>(std::ceil((trajectory.first - (trajectory.moves - preview)) / trajectory.step - 1e-9)));
    const auto held = [&](Eigen::Index k, int order) {  // y_d^(order) at grid index k (0 = first sample)
      if (k < 0) return order == 0 ? trajectory.values(0, 0) : 0.0;
      if (k >= n) return order == 0 ? trajectory.values(0, n - 1) : 0.0;
      return trajectory.values(order, k);
    };
    Eigen::VectorXd phi(shape.size());
    // The delayed copies y_d(t - d dt), d up to N, keep moving for N dt after the last sample:
    // u runs on until they have all reached the held end.
    const Eigen::Index tail = shape.N * dtSteps;
    const auto timeOf = [&](Eigen::Index k) {
      if (k >= 0 && k < n) return trajectory.times[static_cast<std::size_t>(k)];  // the file's own
      return std::round((trajectory.first + static_cast<double>(k) * trajectory.step) * 1e9) / 1e9;
    };
    for (Eigen::Index k = -lead; k < n + tail; ++k) {
      for (int i = 0; i < 2 * shape.N; ++i) phi(i) = held(k - shape.shiftOf(i) * dtSteps, 0);
      for (int order = 1; order <= shape.r; ++order) phi(2 * shape.N + order - 1) = held(k, order);
      t.push_back(timeOf(k));
      u.push_back(K.dot(phi));  // Eq. (9)
    }
    writeErr(QStringLiteral("koopinv: feedforward: y_d is held at its first value %1 before t = %2 and at its last value %3 after "
                            "t = %4 (outside the CSV's time range)\n")
                 .arg(QString::fromStdString(numberText(trajectory.values(0, 0))), QString::fromStdString(numberText(trajectory.first)),
                      QString::fromStdString(numberText(trajectory.values(0, n - 1))), QString::fromStdString(numberText(last))));
  } else {
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(readWholeFile(reference), &error);
    if (error.error != QJsonParseError::NoError || !document.isObject())
      throw InputError(reference, QStringLiteral("expected a reference object such as {\"kind\": \"smooth-step\", ...} (JSON), or a .csv file"));
    const Reference ref = parseReference(document.object(), shape.r, reference);
    double a = 0.0, b = spec->tracking.horizon;
    if (parser.isSet(QStringLiteral("span"))) {
      const QStringList parts = parser.value(QStringLiteral("span")).split(QLatin1Char(','));
      bool okA = false, okB = false;
      if (parts.size() == 2) {
        a = parts[0].toDouble(&okA);
        b = parts[1].toDouble(&okB);
      }
      if (!okA || !okB || !std::isfinite(a) || !std::isfinite(b) || !(b > a))
        throw UsageError{QStringLiteral("--span: expected finite A,B with A < B, got '%1'").arg(parser.value(QStringLiteral("span")))};
    }
    const double step = spec->simulation.step;
    const Eigen::Index dtSteps = wholeSteps(shape.dt, step);
    const Eigen::Index ka = static_cast<Eigen::Index>(std::llround(a / step)), kb = static_cast<Eigen::Index>(std::llround(b / step));
    if (std::abs(static_cast<double>(ka) * step - a) > kTimeTolerance * std::max(1.0, std::abs(a)) ||
        std::abs(static_cast<double>(kb) * step - b) > kTimeTolerance * std::max(1.0, std::abs(b)))
      throw UsageError{QStringLiteral("--span: expected times on the grid of simulation.step = %1, got '%2'")
                           .arg(QString::fromStdString(numberText(step)), parser.value(QStringLiteral("span")))};
    constexpr double kMostSamples = 1e8;  // 800 MB of input: beyond it, surely a mistake
    if ((b - a) / step > kMostSamples)
      throw UsageError{QStringLiteral("--span: expected at most %1 samples of simulation.step = %2, got '%3'")
                           .arg(kMostSamples, 0, 'g', 3)
                           .arg(QString::fromStdString(numberText(step)), parser.value(QStringLiteral("span")))};
    const double moves = ref.kind == ReferenceKind::smooth_step ? std::max(a, ref.start) : a;
    const Eigen::Index first = std::min(ka, static_cast<Eigen::Index>(std::floor((moves - preview) / step + 1e-9)));
    const Eigen::MatrixXd basis = basisOnGrid(ref, shape, step, dtSteps, first, kb);
    const Eigen::RowVectorXd input = operatorInput(K, basis);  // Eq. (9)
    for (Eigen::Index k = first; k <= kb; ++k) {
      t.push_back(gridTime(k, step));
      u.push_back(input(k - first));
    }
  }
  writeWholeFile(parser.value(QStringLiteral("o")), csvText({QStringLiteral("t"), QStringLiteral("u")}, {t, u}), QStringLiteral("-o"));
  writeOut(QStringLiteral("koopinv: feedforward: u = <K, Phi> of run %1 (%2) on [%3, %4] in %5: it starts (N - 1) dt = %6 s before "
                          "the trajectory moves\n")
               .arg(id)
               .arg(QString::fromStdString(chosen->result.caseLabel),
                    QString::fromStdString(numberText(t.front())), QString::fromStdString(numberText(t.back())),
                    parser.value(QStringLiteral("o")), QString::fromStdString(numberText(preview))));
  return kSuccess;
}

}  // namespace

int designCommand(const QStringList& arguments) { return design(arguments); }
int simulateRigCommand(const QStringList& arguments) { return simulateRig(arguments); }
int identifyCommand(const QStringList& arguments) { return identify(arguments); }
int feedforwardCommand(const QStringList& arguments) { return feedforward(arguments); }

}  // namespace koopinv::app
