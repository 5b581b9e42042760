// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv simulate-rig: plays the part of a rig in simulation, with the study's plant and
// disturbances: the plan's experiments (the random streams of koopinv run), or one input.

#include <cmath>
#include <limits>

#include <QCommandLineParser>
#include <QDir>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/cli/rig_options.h"
#include "app/rig/csv_table.h"
#include "app/rig/measurements.h"
#include "app/rig/plan.h"
#include "app/study/report_section.h"
#include "app/study/study_file.h"
#include "common/files.h"
#include "core/number_text.h"
#include "core/random_stream.h"
#include "core/study.h"

namespace koopinv::app {
namespace {

const QString kSimulateRigUsage = QStringLiteral(
    "Usage: koopinv simulate-rig STUDY PLAN_DIR --out DIR [--seed N] [--case LABEL]\n"
    "       koopinv simulate-rig STUDY --apply u.csv -o y.csv [--seed N] [--case LABEL]\n"
    "\n"
    "Plays the part of the rig with the study's plant and disturbances. The first form applies\n"
    "the plan's experiments and writes the measured files experiment-NN.rep-M.csv (t,y) into DIR,\n"
    "drawing the random streams `koopinv run` draws for the same seed. The second applies an\n"
    "input (t,u on the study's grid, e.g. from koopinv feedforward) from rest with the tracking\n"
    "disturbance and writes t,y,y_clean.\n");

int applyInput(const QCommandLineParser& parser, const LoadedStudy& loaded, const CaseSpec& spec) {
  if (!parser.isSet(QStringLiteral("o"))) throw UsageError{QStringLiteral("simulate-rig --apply: expected -o FILE for the output")};
  const CsvTable table = readCsv(parser.value(QStringLiteral("apply")), {QStringLiteral("t"), QStringLiteral("u")});
  const std::vector<double> t = checkedGrid(table, spec.simulation.step);
  const std::vector<double>& uColumn = table.column(QStringLiteral("u"));
  const Eigen::RowVectorXd u = Eigen::Map<const Eigen::RowVectorXd>(uColumn.data(), static_cast<Eigen::Index>(uColumn.size()));
  const Discretisation disc = discretise(spec.plant, spec.simulation.step, spec.simulation.trackWith);
  const BatchResult result = simulateInput(spec.plant, disc, u, spec.tracking.disturbance,
                                           streamKey(seedOf(parser, loaded), Phase::tracking, 0, 0),
                                           std::numeric_limits<double>::infinity());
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

}  // namespace

int simulateRigCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the measurement folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("seed"), QStringLiteral("seed"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("apply"), QStringLiteral("an input to apply"), QStringLiteral("FILE")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")}, QStringLiteral("the output file of --apply"), QStringLiteral("FILE")});
  if (parseOrHelp(parser, arguments, kSimulateRigUsage)) return kSuccess;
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
  // How the study's report presents it is no part of the experiments.
  if (withoutPresentation(singleCaseDocument(loaded, chooseCase(loaded, named))) !=
      withoutPresentation(plan.manifest[QStringLiteral("study")].toObject()))
    throw InputError(QDir(words[1]).filePath(kManifest),
                     QStringLiteral("the plan was designed for another version of case '%1' (its study differs from %2's): design it again")
                         .arg(planned, words.front()));
  const CaseSpec& spec = plan.spec;
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const Eigen::MatrixXd inputs = planInputs(plan);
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

}  // namespace koopinv::app
