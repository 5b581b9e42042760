// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv design: the identification experiments of a study's case, as files for a real plant
// (app/rig/plan.h).

#include <QCommandLineParser>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "app/cli/rig_options.h"
#include "app/rig/plan.h"
#include "app/study/study_file.h"
#include "core/number_text.h"

namespace koopinv::app {
namespace {

const QString kDesignUsage = QStringLiteral(
    "Usage: koopinv design STUDY --out DIR [--case LABEL]\n"
    "\n"
    "Writes the identification experiments of the study's case for a real plant: one CSV per\n"
    "experiment (columns t,u on the study's grid), manifest.json (the study, N, dt, r, the design,\n"
    "the sample and reading times, the files and their SHA-256) and PLAN.txt (what to apply and\n"
    "what to record). DIR must be new or empty. --case chooses the case of a study with several.\n");

}  // namespace

int designCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("out"), QStringLiteral("the plan folder"), QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("case"), QStringLiteral("the case"), QStringLiteral("LABEL")});
  if (parseOrHelp(parser, arguments, kDesignUsage)) return kSuccess;
  const QStringList words = parser.positionalArguments();
  if (words.size() != 1) throw UsageError{QStringLiteral("design: expected one study, got %1 arguments").arg(words.size())};
  if (!parser.isSet(QStringLiteral("out"))) throw UsageError{QStringLiteral("design: expected --out DIR, the folder of the plan")};
  const QString out = parser.value(QStringLiteral("out"));
  const LoadedStudy loaded = loadStudy(words.front());
  for (const std::string& warning : loaded.warnings)
    writeErr(QStringLiteral("koopinv: warning: %1: %2\n").arg(QString::fromStdString(loaded.study.name), QString::fromStdString(warning)));
  const std::size_t index = chooseCase(loaded, parser);
  const ExperimentPlan plan = writePlan(out, loaded, index);
  const int count = plan.experiments();
  writeOut(QStringLiteral("koopinv: design: %1 experiment(s) x %2 repetition(s) of %3 s each in %4 (read PLAN.txt)\n")
               .arg(count)
               .arg(plan.repetitions)
               .arg(QString::fromStdString(numberText(gridTime(plan.lastStep(), plan.step))), out));
  return kSuccess;
}

}  // namespace koopinv::app
