// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/rig/plan.h"

#include <algorithm>
#include <cmath>

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>

#include "app/rig/csv_table.h"
#include "common/files.h"
#include "common/json_text.h"
#include "common/version.h"
#include "core/number_text.h"
#include "core/study.h"

namespace koopinv::app {
namespace {

const QString kPlanFormat = QStringLiteral("koopinv experiment plan");
constexpr int kPlanFormatVersion = 1;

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

}  // namespace

double gridTime(Eigen::Index k, double step) {
  const double perSecond = std::round(1.0 / step);
  if (perSecond >= 1.0 && std::abs(perSecond * step - 1.0) < 1e-12) return static_cast<double>(k) / perSecond;
  return static_cast<double>(k) * step;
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

QJsonObject singleCaseDocument(const LoadedStudy& loaded, std::size_t index) {
  QJsonObject document = loaded.resolved;
  document.insert(QStringLiteral("cases"), QJsonArray{loaded.resolved[QStringLiteral("cases")].toArray().at(static_cast<qsizetype>(index))});
  document.remove(QStringLiteral("seeds"));
  document.remove(QStringLiteral("store_series"));  // it may name the other cases
  document.insert(QStringLiteral("seed"), static_cast<qint64>(loaded.study.seed));
  return document;
}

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

Eigen::MatrixXd planInputs(const Plan& plan) {
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  Eigen::MatrixXd inputs(count, p.lastStep() + 1);
  for (int e = 0; e < count; ++e) {
    const CsvTable table = readCsv(QDir(plan.directory).filePath(plan.files[e]), {QStringLiteral("t"), QStringLiteral("u")});
    if (static_cast<Eigen::Index>(table.rows()) != inputs.cols())
      throw InputError(table.path, QStringLiteral("expected %1 rows, got %2").arg(inputs.cols()).arg(table.rows()));
    const std::vector<double>& u = table.column(QStringLiteral("u"));
    for (Eigen::Index k = 0; k < inputs.cols(); ++k) inputs(e, k) = u[static_cast<std::size_t>(k)];
  }
  return inputs;
}

ExperimentPlan writePlan(const QString& out, const LoadedStudy& loaded, std::size_t index) {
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
  return plan;
}

}  // namespace koopinv::app
