// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/cli.h"

#include <exception>
#include <optional>

#include <QtGlobal>

#include <Eigen/Core>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/compare_command.h"
#include "app/cli/exit_codes.h"
#include "common/errors.h"
#include "common/suggestion.h"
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
    "  plot RUN -o FILE     one figure of a stored run's series, PNG or PDF (koopinv plot --help)\n"
    "  compare REF NEW      compare figures with their references (koopinv compare --help)\n"
    "  db check|merge       check the run database; merge the databases of a study's shards\n"
    "  studies              list the built-in studies\n"
    "  studies show NAME    print a built-in study file (a template for your own)\n"
    "\n"
    "On a real plant (koopinv COMMAND --help):\n"
    "  design STUDY --out PLAN           the experiments to apply, as CSV files, with PLAN.txt\n"
    "  identify PLAN [--measured DIR]    K from the measured outputs, stored as a run\n"
    "  feedforward RUN --reference REF -o u.csv\n"
    "                                    the input u = <K, Phi> for a desired trajectory\n"
    "  simulate-rig STUDY PLAN --out DIR  play the rig in simulation (or --apply u.csv -o y.csv)\n"
    "\n"
    "Options:\n"
    "  -h, --help           this help (koopinv help COMMAND or koopinv COMMAND --help for a\n"
    "                       command's options)\n"
    "  --version            the version of koopinv and of its libraries\n"
    "\n"
    "Exit codes: 0 success; 1 differences found (compare, runs diff); 2 the input or the\n"
    "environment cannot be used (runs completed before the problem are kept, and listed);\n"
    "3 internal failure (a bug); 130 / 143 interrupted by SIGINT / SIGTERM (completed runs are\n"
    "kept, none is partial).\n");

const QStringList kCommands = {QStringLiteral("run"),    QStringLiteral("runs"),         QStringLiteral("report"),
                               QStringLiteral("compare"), QStringLiteral("db"),          QStringLiteral("studies"),
                               QStringLiteral("design"),  QStringLiteral("simulate-rig"), QStringLiteral("identify"),
                               QStringLiteral("feedforward"), QStringLiteral("plot")};

/// "run, runs, ..., feedforward or plot".
QString commandList() { return kCommands.mid(0, kCommands.size() - 1).join(QStringLiteral(", ")) + QStringLiteral(" or ") + kCommands.last(); }

/// "unknown command 'rn'; did you mean 'run'? (expected run, runs, ...)", the suggestion when
/// one is close; `prefix` is "" or "help: ".
UsageError unknownCommand(const QString& prefix, const QString& command) {
  const std::optional<QString> closest = closestName(command, kCommands);
  return UsageError{QStringLiteral("%1unknown command '%2'%3 (expected %4)")
                        .arg(prefix, command, closest ? QStringLiteral("; did you mean '%1'?").arg(*closest) : QString(), commandList())};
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
    if (command == QStringLiteral("--help") || command == QStringLiteral("-h") || (command == QStringLiteral("help") && arguments.size() < 3)) {
      writeOut(kUsage);
      return kSuccess;
    }
    if (command.isEmpty()) {
      writeErr(QStringLiteral("koopinv: error: expected a command\n\n") + kUsage);
      return kInvalidInput;
    }
    if (command == QStringLiteral("help")) {
      // koopinv help COMMAND: that command's help, as koopinv COMMAND --help prints it.
      const QString topic = arguments[2];
      if (!kCommands.contains(topic)) throw unknownCommand(QStringLiteral("help: "), topic);
      return runCli(QStringList{arguments.value(0), topic, QStringLiteral("--help")});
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
    if (command == QStringLiteral("plot")) return plotCommand(rest);
    throw unknownCommand(QString(), command);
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
