// SPDX-License-Identifier: GPL-3.0-or-later
// "Did you mean": a mistyped option of any command, or a mistyped command, gets the one meant.

#include <gtest/gtest.h>

#include <QRegularExpression>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {
namespace {

// Every long option a command's help names, typed with its first two letters swapped, is
// suggested back: the options are read from Qt's parser (its own help text), which must
// therefore know all of them. Names of fewer than 3 letters are too short for a suggestion; an
// option of another command that a help mentions is skipped.
TEST(Suggestions, EveryOptionOfEveryCommandIsSuggestedForItsTypo) {
  const QTemporaryDir dir;
  const QRegularExpression option(QStringLiteral(R"(--([a-z][a-z0-9-]*))"));
  int checked = 0;
  for (const QString& command : {QStringLiteral("run"), QStringLiteral("report"), QStringLiteral("compare"), QStringLiteral("studies"),
                                 QStringLiteral("design"), QStringLiteral("identify"), QStringLiteral("feedforward"),
                                 QStringLiteral("simulate-rig")}) {
    const Outcome help = koopinvIn(dir.path(), {command, QStringLiteral("--help")});
    ASSERT_EQ(help.exitCode, 0) << command.toStdString();
    QStringList names;
    for (auto it = option.globalMatch(QString::fromUtf8(help.out)); it.hasNext();) {
      const QString name = it.next().captured(1);
      if (name.size() >= 3 && !names.contains(name)) names.append(name);
    }
    EXPECT_FALSE(names.isEmpty()) << command.toStdString() << ": no option found in its help";
    for (const QString& name : names) {
      const QString typo = QStringLiteral("--") + name[1] + name[0] + name.mid(2);
      const Outcome outcome = koopinvIn(dir.path(), {command, typo});
      EXPECT_EQ(outcome.exitCode, 2) << command.toStdString() << ' ' << typo.toStdString();
      if (outcome.err.contains(QStringLiteral("unknown option '%1'; did you mean '--%2'?").arg(typo, name).toUtf8())) {
        ++checked;
        continue;
      }
      const Outcome itself = koopinvIn(dir.path(), {command, "--" + name});
      EXPECT_TRUE(itself.err.contains(QStringLiteral("unknown option '--%1'").arg(name).toUtf8()))
          << command.toStdString() << ' ' << typo.toStdString() << ": " << outcome.err.toStdString();
    }
  }
  EXPECT_GE(checked, 30);  // 37 when this was written, 15 of them run's
}

TEST(Suggestions, OptionsAreNamedAsTypedAndFarOnesGetNoSuggestion) {
  const QTemporaryDir dir;
  const auto errorOf = [&](const QStringList& arguments) {
    const Outcome outcome = koopinvIn(dir.path(), arguments);
    EXPECT_EQ(outcome.exitCode, 2);
    return QString::fromUtf8(outcome.err.left(outcome.err.indexOf('\n')));
  };
  EXPECT_EQ(errorOf({"run", "--fast"}), "koopinv: error: unknown option '--fast'");
  EXPECT_EQ(errorOf({"run", "--fast=3"}), "koopinv: error: unknown option '--fast'");
  EXPECT_EQ(errorOf({"run", "-x"}), "koopinv: error: unknown option '-x'");
  EXPECT_EQ(errorOf({"run", "-seed", "3"}), "koopinv: error: unknown option '-seed'; did you mean '--seed'?");
  EXPECT_EQ(errorOf({"run", "--Seed", "3"}), "koopinv: error: unknown option '--Seed'; did you mean '--seed'?");
  EXPECT_EQ(errorOf({"run", "--no_store"}), "koopinv: error: unknown option '--no_store'; did you mean '--no-store'?");
  EXPECT_EQ(errorOf({"runs", "list", "--lmit", "3"}), "koopinv: error: unknown option '--lmit'; did you mean '--limit'?");
  // The first unknown option is named.
  EXPECT_EQ(errorOf({"run", "--seed", "2", "--jsn", "--fast"}), "koopinv: error: unknown option '--jsn'; did you mean '--json'?");
}

TEST(Suggestions, CommandsGetTheOneMeant) {
  const QTemporaryDir dir;
  const QString expected = QStringLiteral("(expected run, runs, report, compare, db, studies, design, simulate-rig, identify, feedforward or plot)");
  for (const auto& [typed, meant] : std::vector<std::pair<QString, QString>>{
           {"rn", "run"}, {"rpeort", "report"}, {"studys", "studies"}, {"simulate_rig", "simulate-rig"}, {"Design", "design"}}) {
    const Outcome outcome = koopinvIn(dir.path(), {typed});
    EXPECT_EQ(outcome.exitCode, 2);
    EXPECT_TRUE(outcome.err.startsWith(
        QStringLiteral("koopinv: error: unknown command '%1'; did you mean '%2'? %3\n").arg(typed, meant, expected).toUtf8()))
        << outcome.err.toStdString();
  }
  const Outcome help = koopinvIn(dir.path(), {"help", "rnu"});
  EXPECT_TRUE(help.err.startsWith(QStringLiteral("koopinv: error: help: unknown command 'rnu'; did you mean 'run'? %1\n").arg(expected).toUtf8()))
      << help.err.toStdString();
  const Outcome far = koopinvIn(dir.path(), {"fly"});
  EXPECT_TRUE(far.err.startsWith(QStringLiteral("koopinv: error: unknown command 'fly' %1\n").arg(expected).toUtf8())) << far.err.toStdString();
}

}  // namespace
}  // namespace koopinv::testing
