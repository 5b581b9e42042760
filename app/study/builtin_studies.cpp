// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/builtin_studies.h"

#include <vector>

#include <QDir>
#include <QFile>

namespace koopinv::app {

namespace {

const QString kResourceDir = QStringLiteral(":/studies");

struct Alias {
  QString name;
  QStringList studies;
};

const std::vector<Alias>& aliases() {
  static const std::vector<Alias> table = {
      {QStringLiteral("paper"),
       {QStringLiteral("paper-nominal"), QStringLiteral("paper-disturbed"),
        QStringLiteral("paper-monte-carlo")}},
  };
  return table;
}

}  // namespace

QStringList builtinStudyNames() {
  QStringList names;
  const QStringList files =
      QDir(kResourceDir).entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name);
  for (const QString& file : files) names.append(file.chopped(5));
  names.sort();
  return names;
}

QStringList builtinStudyAliases() {
  QStringList names;
  for (const Alias& alias : aliases()) names.append(alias.name);
  names.sort();
  return names;
}

std::optional<QByteArray> builtinStudyText(const QString& name) {
  if (!builtinStudyNames().contains(name)) return std::nullopt;
  QFile file(kResourceDir + QLatin1Char('/') + name + QStringLiteral(".json"));
  if (!file.open(QIODevice::ReadOnly)) return std::nullopt;
  return file.readAll();
}

QStringList expandStudyName(const QString& name) {
  for (const Alias& alias : aliases())
    if (alias.name == name) return alias.studies;
  return {name};
}

}  // namespace koopinv::app
