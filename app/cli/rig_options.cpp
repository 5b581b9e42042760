// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/rig_options.h"

#include "app/cli/command_line.h"

namespace koopinv::app {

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

std::uint64_t seedOf(const QCommandLineParser& parser, const LoadedStudy& loaded) {
  if (!parser.isSet(QStringLiteral("seed"))) return loaded.study.seed;
  return parseSeed(parser.value(QStringLiteral("seed")), QStringLiteral("--seed"));
}

}  // namespace koopinv::app
