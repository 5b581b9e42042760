// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv feedforward: the input u = <K, Phi> (Eq. (9)) of a stored run's K for a desired
// trajectory, a reference object or a sampled trajectory (app/rig/trajectory.h).

#include <algorithm>
#include <cmath>

#include <QCommandLineParser>
#include <QJsonDocument>
#include <QJsonParseError>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/rig/csv_table.h"
#include "app/rig/plan.h"
#include "app/rig/trajectory.h"
#include "app/store/run_database.h"
#include "app/study/study_file.h"
#include "common/files.h"
#include "core/diagnostics.h"
#include "core/koopman_operator.h"
#include "core/number_text.h"
#include "core/study.h"

namespace koopinv::app {
namespace {

/// Warns on stderr when the trajectory's basis lies outside the span K was trained on
/// (core/diagnostics.h, outside-training): the basis at the columns spreadSteps picks, as run does.
void warnOutsideTraining(const CaseSpec& spec, const Eigen::MatrixXd& basis) {
  const ExperimentPlan plan = experimentPlan(spec);
  const Eigen::MatrixXd span = trainingSpan(trainingReference(spec), plan, spec.identification.rankThreshold);
  const std::vector<Eigen::Index> columns = spreadSteps(0, basis.cols() - 1);
  Eigen::MatrixXd points(basis.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) points.col(static_cast<Eigen::Index>(j)) = basis.col(columns[j]);
  if (const std::optional<Warning> warning = outsideTraining(span, points))
    writeErr(QStringLiteral("koopinv: warning: feedforward: %1 [%2]\n")
                 .arg(QString::fromStdString(warning->message), QString::fromStdString(warning->code)));
}

const QString kFeedforwardUsage = QStringLiteral(
    "Usage: koopinv feedforward RUN_ID --reference REF -o u.csv [--case LABEL] [--span A,B] [--db PATH]\n"
    "\n"
    "Writes the input u = <K, Phi> (Eq. (9)) of a stored run's K for a desired trajectory. REF is\n"
    "a reference object as in a study file (.json; on [A, B], default [0, tracking.horizon]) or a\n"
    "CSV of t,y_d on a uniform grid with optional derivative columns y_d1..y_dr (when absent, a\n"
    "Savitzky-Golay differentiator estimates them, with a warning). u starts (N - 1) dt before\n"
    "the trajectory starts to move (the preview); outside a CSV's range y_d is held at its first\n"
    "and last values.\n");

}  // namespace

int feedforwardCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("reference"), QStringLiteral("the desired trajectory"), QStringLiteral("REF")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")}, QStringLiteral("the input file"), QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("span"), QStringLiteral("the time span of a JSON reference"), QStringLiteral("A,B")});
  addDatabaseOption(parser);
  if (parseOrHelp(parser, arguments, kFeedforwardUsage)) return kSuccess;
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
    if (!trajectory.warning.isEmpty()) writeErr(QStringLiteral("koopinv: warning: %1\n").arg(trajectory.warning));
    const Eigen::Index dtSteps = wholeSteps(shape.dt, trajectory.step);
    const Eigen::Index n = trajectory.values.cols();
    const double last = trajectory.first + static_cast<double>(n - 1) * trajectory.step;
    // u starts (N - 1) dt before y_d moves, or where the CSV starts if that is earlier.
    const Eigen::Index lead = std::max<Eigen::Index>(
        0, static_cast<Eigen::Index>(std::ceil((trajectory.first - (trajectory.moves - preview)) / trajectory.step - 1e-9)));
    // The delayed copies y_d(t - d dt), d up to N, keep moving for N dt after the last sample:
    // u runs on until they have all reached the held end.
    const Eigen::Index tail = shape.N * dtSteps;
    const auto timeOf = [&](Eigen::Index k) {
      if (k >= 0 && k < n) return trajectory.times[static_cast<std::size_t>(k)];  // the file's own
      return std::round((trajectory.first + static_cast<double>(k) * trajectory.step) * 1e9) / 1e9;
    };
    const Eigen::MatrixXd basis = basisOnSamples(trajectory.values, shape, dtSteps, -lead, n + tail - 1);
    warnOutsideTraining(*spec, basis);
    const Eigen::RowVectorXd input = operatorInput(K, basis);  // Eq. (9)
    for (Eigen::Index k = -lead; k < n + tail; ++k) {
      t.push_back(timeOf(k));
      u.push_back(input(k + lead));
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
    warnOutsideTraining(*spec, basis);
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

}  // namespace koopinv::app
