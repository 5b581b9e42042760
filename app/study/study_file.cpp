// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/study_file.h"

#include <algorithm>
#include <optional>
#include <utility>

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>

#include "app/study/builtin_studies.h"
#include "app/study/case_merge.h"
#include "app/study/case_reader.h"
#include "app/study/json_reader.h"
#include "app/study/report_section.h"
#include "app/study/sweep.h"
#include "common/files.h"
#include "common/json_duplicate_key.h"
#include "common/suggestion.h"

namespace koopinv::app {

using namespace studyfile;

namespace {

const QStringList& studyKeys() {
  static const QStringList keys = QStringList{"name", "description", "seed", "seeds"} + caseKeys() +
                                  QStringList{"cases", "sweep", "store_series", "report"};
  return keys;
}

/// The label of the one case of a study without "cases".
const QString kDefaultLabel = QStringLiteral("default");

void addUnique(std::vector<std::string>& list, const std::string& item) {
  if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
}

/// 1-based line and column of byte `offset` of `text` (the column counts bytes).
std::pair<int, int> lineAndColumn(const QByteArray& text, qsizetype offset) {
  int line = 1, column = 1;
  for (qsizetype i = 0; i < std::min(offset, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

/// Qt's parse error as a line and column, with the usual cause: Qt notices a missing comma only
/// at the next member, on the next line, so when the token it stopped at follows a line break,
/// the end of the line before is named.
QString jsonErrorText(const QByteArray& json, const QJsonParseError& error) {
  const qsizetype at = std::clamp<qsizetype>(error.offset, 0, json.size());
  const auto [line, column] = lineAndColumn(json, at);
  QString text = QStringLiteral("not valid JSON at line %1, column %2: %3").arg(line).arg(column).arg(error.errorString());
  const auto space = [&](qsizetype i) { return json[i] == ' ' || json[i] == '\t' || json[i] == '\r' || json[i] == '\n'; };
  qsizetype start = at;  // the start of the token Qt stopped in or after
  while (start > 0 && !space(start - 1)) --start;
  qsizetype before = start;  // just after the token before it
  while (before > 0 && space(before - 1)) --before;
  const int previousLine = lineAndColumn(json, before).first;
  switch (error.error) {
    case QJsonParseError::UnterminatedObject:
    case QJsonParseError::UnterminatedArray:
    case QJsonParseError::MissingValueSeparator:
      if (at < json.size() && previousLine < lineAndColumn(json, start).first)
        text += QStringLiteral(" (a missing comma at the end of line %1?)").arg(previousLine);
      else if (at >= json.size())
        text += QStringLiteral(" (a missing } or ] at the end?)");
      break;
    case QJsonParseError::MissingObject:
      text += QStringLiteral(" (a comma after the last member?)");
      break;
    default:
      break;
  }
  return text;
}

}  // namespace

Reference parseReference(const QJsonValue& value, int relativeDegree, const QString& path) {
  return readReference(Node{value, path}, relativeDegree);
}

LoadedStudy parseStudy(const QByteArray& json, const QString& source) {
  QJsonParseError parseError;
  const QJsonDocument document = QJsonDocument::fromJson(json, &parseError);
  if (parseError.error != QJsonParseError::NoError) throw InputError(source, jsonErrorText(json, parseError));
  // Qt keeps the last of two equal keys: a study that says a thing twice is refused instead.
  if (const std::optional<DuplicateKey> duplicate = firstDuplicateKey(json)) {
    const auto [line, column] = lineAndColumn(json, duplicate->offset);
    const auto [firstLine, firstColumn] = lineAndColumn(json, duplicate->first);
    throw InputError(source, QStringLiteral("%1duplicate key \"%2\" at line %3, column %4 (the first at line %5, column %6)")
                                 .arg(duplicate->path.isEmpty() ? QString() : duplicate->path + QStringLiteral(": "), duplicate->key)
                                 .arg(line)
                                 .arg(column)
                                 .arg(firstLine)
                                 .arg(firstColumn));
  }
  if (!document.isObject())
    throw InputError(source,
                     QStringLiteral("expected a JSON object at the top level, got an array"));

  QJsonObject top = document.object();
  // "$schema" names the JSON Schema an editor checks the file with (assets/study.schema.json);
  // it is no part of the study.
  const QString schemaKey = QStringLiteral("$schema");
  if (top.contains(schemaKey)) {
    if (!top.value(schemaKey).isString()) reject(Node{top.value(schemaKey), schemaKey}, QStringLiteral("a string (the URI of a JSON Schema)"));
    top.remove(schemaKey);
  }
  const Node root{top, QString()};
  object(root, studyKeys());

  LoadedStudy loaded;
  loaded.source = source;
  Study& study = loaded.study;
  const QString name = nonEmptyString(root.field("name"));
  study.name = name.toStdString();
  const Node descriptionNode = root.field("description");
  if (!descriptionNode.missing() && !descriptionNode.value.isString())
    reject(descriptionNode, QStringLiteral("a string"));
  const QString description = descriptionNode.value.toString();
  study.description = description.toStdString();
  const Node seedNode = root.field("seed");
  if (!seedNode.missing()) {
    const std::optional<qint64> seed = integral(seedNode.value);
    if (!seed || *seed < 0) reject(seedNode, QStringLiteral("a non-negative integer"));
    study.seed = static_cast<std::uint64_t>(*seed);
  }
  const Node seedsNode = root.field("seeds");
  if (!seedsNode.missing()) {
    if (!seedNode.missing())
      throw InputError(seedsNode.path, QStringLiteral("expected either seed or seeds, got both"));
    if (!seedsNode.value.isArray() || seedsNode.value.toArray().isEmpty())
      reject(seedsNode, QStringLiteral("a non-empty array of distinct non-negative integers"));
    for (qsizetype i = 0; i < seedsNode.value.toArray().size(); ++i) {
      const Node entry = seedsNode.element(i);
      const std::optional<qint64> seed = integral(entry.value);
      if (!seed || *seed < 0) reject(entry, QStringLiteral("a non-negative integer"));
      const auto value = static_cast<std::uint64_t>(*seed);
      if (std::find(study.seeds.begin(), study.seeds.end(), value) != study.seeds.end())
        reject(entry, QStringLiteral("a seed not listed before"));
      study.seeds.push_back(value);
    }
    study.seed = study.seeds.front();
  }
  const Node reportNode = root.field("report");
  if (!reportNode.missing()) loaded.report = readReportSection(reportNode);

  const CaseReading base = readCase(top, kDefaultLabel);

  Node casesNode = root.field("cases");
  if (casesNode.missing())
    casesNode.value = QJsonArray{QJsonObject{{"label", kDefaultLabel}}};
  else if (!casesNode.value.isArray() || casesNode.value.toArray().isEmpty())
    reject(casesNode, QStringLiteral("a non-empty array of objects"));

  const Node sweepNode = root.field("sweep");
  const std::vector<SweepPoint> points = sweepNode.missing() ? std::vector<SweepPoint>{SweepPoint{}}
                                                             : sweepPoints(sweepAxes(sweepNode));
  const bool swept = !sweepNode.missing();
  const bool namedCases = !root.field("cases").missing();

  QJsonArray resolvedCases;
  QStringList caseLabels;  // as written
  QStringList labels;      // of every case run, sweep points included
  for (qsizetype i = 0; i < casesNode.value.toArray().size(); ++i) {
    const Node entry = casesNode.element(i);
    QJsonObject written = object(entry, QStringList{"label"} + caseKeys());
    const Node labelNode = entry.field("label");
    const QString caseLabel = nonEmptyString(labelNode);
    if (const qsizetype j = caseLabels.indexOf(caseLabel); j >= 0)
      reject(labelNode, QStringLiteral("a unique label (cases[%1] has it too)").arg(j));
    caseLabels.append(caseLabel);
    written.remove("label");

    for (const SweepPoint& point : points) {
      // A sweep point overrides the case as the case overrides the study.
      const QJsonObject override = merged(written, point.override);
      const QString label = !swept ? caseLabel : namedCases ? caseLabel + ' ' + point.label : point.label;
      CaseReading reading;
      try {
        reading = readCase(merged(top, override), label);
      } catch (const InputError& e) {
        if (swept && fromOverride(point.override, e.path()))
          throw InputError(QStringLiteral("sweep[\"%1\"]").arg(e.path()), e.reason() + " (at the point " + point.label + ")");
        if (fromOverride(written, e.path()))
          throw InputError(entry.path + '.' + e.path(), e.reason() + (swept ? " (at the sweep point " + point.label + ")" : QString()));
        throw InputError(e.path(), e.reason() + " (in " + (swept ? "the sweep point " + point.label : entry.path) + ")");
      }
      const QString warningPath = override.contains("plant") ? entry.path + ".plant" : "plant";
      for (const std::string& warning : reading.warnings)
        addUnique(loaded.warnings, warningPath.toStdString() + ": " + warning);
      for (const std::string& warning : reading.fieldWarnings) {
        const QString path = QString::fromStdString(warning).section(QStringLiteral(": "), 0, 0);
        addUnique(loaded.warnings, (fromOverride(override, path) ? entry.path.toStdString() + "." : std::string()) + warning);
      }
      if (!swept) {
        QJsonObject resolvedCase = merged(written, difference(reading.json, base.json));
        resolvedCase.insert("label", caseLabel);
        resolvedCases.append(resolvedCase);
      }
      labels.append(label);
      study.cases.push_back(std::move(reading.spec));
    }
  }
  // Every entry (case, test reference) is stored under its label: they must differ.
  QStringList entries;
  for (const CaseSpec& spec : study.cases) {
    for (const TestReference& test : testReferences(spec)) {
      const QString entry = QString::fromStdString(entryLabel(spec, test));
      if (entries.contains(entry))
        throw InputError(QStringLiteral("cases"), QStringLiteral("expected every entry label \"<case> / <reference>\" to be unique, got \"%1\" twice")
                                                      .arg(entry));
      entries << entry;
    }
  }
  loaded.storeSeries = storedSeries(root.field("store_series"), labels, swept);

  if (swept) {
    // A sweep study is stored as written (with its seed): its hundreds of cases are derived
    // from it, and parsing it again gives the same cases.
    loaded.resolved = top;
    if (!reportNode.missing()) loaded.resolved.insert("report", loaded.report);
    if (study.seeds.empty()) loaded.resolved.insert("seed", static_cast<qint64>(study.seed));
    return loaded;
  }
  loaded.resolved = base.json;
  loaded.resolved.insert("name", name);
  loaded.resolved.insert("description", description);
  if (study.seeds.empty()) {
    loaded.resolved.insert("seed", static_cast<qint64>(study.seed));
  } else {
    loaded.resolved.insert("seeds", root.field("seeds").value);
  }
  loaded.resolved.insert("cases", resolvedCases);
  if (!root.field("store_series").missing()) loaded.resolved.insert("store_series", root.field("store_series").value);
  if (!reportNode.missing()) loaded.resolved.insert("report", loaded.report);
  return loaded;
}

LoadedStudy loadStudy(const QString& nameOrPath) {
  if (const std::optional<QByteArray> text = builtinStudyText(nameOrPath))
    return parseStudy(*text, QStringLiteral("built-in"));
  if (const QStringList studies = expandStudyName(nameOrPath); studies.size() > 1)
    throw InputError(QStringLiteral("study"),
                     QStringLiteral("'%1' names several built-in studies (%2); load them one "
                                    "at a time")
                         .arg(nameOrPath, studies.join(QStringLiteral(", "))));
  if (!QFileInfo::exists(nameOrPath)) {
    QStringList known = builtinStudyAliases() + builtinStudyNames();
    known.sort();
    const std::optional<QString> closest = closestName(nameOrPath, known);
    throw InputError(QStringLiteral("study"),
                     QStringLiteral("no built-in study or file named '%1'%2 (built-in studies: %3)")
                         .arg(nameOrPath, closest ? QStringLiteral("; did you mean '%1'?").arg(*closest) : QString(),
                              known.join(QStringLiteral(", "))));
  }
  return parseStudy(readWholeFile(nameOrPath), nameOrPath);
}


}  // namespace koopinv::app
