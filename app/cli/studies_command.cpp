// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv studies: the built-in studies, and the text of one (a template for a user's own).

#include <QCommandLineParser>
#include <QJsonArray>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "app/cli/exit_codes.h"
#include "common/suggestion.h"
#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"

namespace koopinv::app {

int studiesCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  if (parseOrHelp(parser, arguments, QStringLiteral("Usage: koopinv studies [--json]\n       koopinv studies show NAME\n")))
    return kSuccess;
  const QStringList positional = parser.positionalArguments();
  if (positional.isEmpty()) {
    QJsonArray list;
    QString text;
    for (const QString& name : builtinStudyNames()) {
      const LoadedStudy loaded = loadStudy(name);
      const QString description = QString::fromStdString(loaded.study.description);
      list.append(QJsonObject{{QStringLiteral("name"), name},
                              {QStringLiteral("description"), description},
                              {QStringLiteral("cases"), static_cast<int>(loaded.study.cases.size())}});
      text += QStringLiteral("%1  %2\n").arg(name, -20).arg(description);
    }
    for (const QString& alias : builtinStudyAliases()) {
      const QStringList members = expandStudyName(alias);
      list.append(QJsonObject{{QStringLiteral("name"), alias},
                              {QStringLiteral("studies"), QJsonArray::fromStringList(members)}});
      text += QStringLiteral("%1  the studies %2\n").arg(alias, -20).arg(members.join(QStringLiteral(", ")));
    }
    if (parser.isSet(QStringLiteral("json"))) {
      writeJson(QJsonObject{{QStringLiteral("studies"), list}});
    } else {
      writeOut(text);
    }
    return kSuccess;
  }
  if (positional.size() == 2 && positional[0] == QStringLiteral("show")) {
    const QString& name = positional[1];
    if (builtinStudyAliases().contains(name)) {
      throw UsageError{QStringLiteral("studies show: '%1' names several studies (%2); expected one of them")
                           .arg(name, expandStudyName(name).join(QStringLiteral(", ")))};
    }
    const std::optional<QByteArray> text = builtinStudyText(name);
    if (!text) {
      const std::optional<QString> closest = closestName(name, builtinStudyNames());
      throw UsageError{QStringLiteral("studies show: no built-in study named '%1'%2 (built-in studies: %3)")
                           .arg(name, closest ? QStringLiteral("; did you mean '%1'?").arg(*closest) : QString(),
                                builtinStudyNames().join(QStringLiteral(", ")))};
    }
    writeOut(QString::fromUtf8(*text));
    return kSuccess;
  }
  throw UsageError{QStringLiteral("studies: expected no argument or 'show NAME', got '%1'")
                       .arg(positional.join(QLatin1Char(' ')))};
}

}  // namespace koopinv::app
