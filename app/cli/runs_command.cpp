// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv runs: browse the run database (list, show, diff, export, delete); it never creates or
// changes a database it was not asked to change.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <QJsonArray>
#include <QJsonDocument>
#include <QTimeZone>

#include "app/cli/command_line.h"
#include "app/cli/commands.h"
#include "common/suggestion.h"
#include "common/files.h"
#include "app/cli/exit_codes.h"
#include "common/json_text.h"
#include "app/store/run_database.h"
#include "app/run/run_output.h"
#include "app/study/report_section.h"
#include "app/study/study_file.h"

namespace koopinv::app {
namespace {

const QString kRunsUsage = QStringLiteral(
    "Usage: koopinv runs list [--study NAME] [--since DATE] [--limit N] [--wide] [--json]\n"
    "       koopinv runs show ID [--study | --json]\n"
    "       koopinv runs diff ID1 ID2 [--json]\n"
    "       koopinv runs export ID [--case LABEL] [--format csv|json] [-o FILE]\n"
    "       koopinv runs delete ID...\n"
    "\n"
    "Every command takes --db PATH (default: $KOOPINV_DB, else koopinv.sqlite here).\n"
    "runs list keeps each line within 120 columns (the best and worst max_abs_error when the\n"
    "cases do not fit; --wide: every case); runs show --study prints the resolved study, a study\n"
    "file that replays the run (koopinv runs show ID --study > again.json; koopinv run again.json).\n"
    "DATE is 2026-12-01 or 2026-12-01T08:00:00 (UTC).\n");

QString whenText(const QDateTime& time) {
  return time.toUTC().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
}

QString valueText(double value) {
  return std::isfinite(value) ? QString::number(value, 'g', 4) : QStringLiteral("n/a");
}

QDateTime sinceOption(const QString& text) {
  QDateTime time = QDateTime::fromString(text, Qt::ISODate);
  if (!time.isValid()) {
    const QDate date = QDate::fromString(text, Qt::ISODate);
    if (date.isValid()) time = date.startOfDay(Qt::UTC);
  }
  if (!time.isValid())
    throw UsageError{QStringLiteral("--since: expected a date such as 2026-12-01 or 2026-12-01T08:00:00, got '%1'").arg(text)};
  if (time.timeSpec() == Qt::LocalTime) time.setTimeSpec(Qt::UTC);
  return time;
}

QJsonObject provenanceJson(const RunProvenance& p) {
  return QJsonObject{{QStringLiteral("started_at"), p.started.toUTC().toString(Qt::ISODateWithMs)},
                     {QStringLiteral("finished_at"), p.finished.toUTC().toString(Qt::ISODateWithMs)},
                     {QStringLiteral("wall_seconds"), p.wallSeconds},
                     {QStringLiteral("compute_seconds"), p.computeSeconds},
                     {QStringLiteral("threads"), p.threads},
                     {QStringLiteral("command"), p.command},
                     {QStringLiteral("code_version"), p.codeVersion},
                     {QStringLiteral("code_dirty"), p.codeDirty},
                     {QStringLiteral("eigen_version"), p.eigenVersion},
                     {QStringLiteral("qt_version"), p.qtVersion},
                     {QStringLiteral("sqlite_version"), p.sqliteVersion},
                     {QStringLiteral("compiler"), p.compiler},
                     {QStringLiteral("host"), p.host}};
}

QJsonObject storedRunJson(const StoredRun& run) {
  QJsonArray cases;
  for (const StoredCase& c : run.cases) {
    QJsonObject json = caseJson(c.result);
    if (!c.diagnosed) json[QStringLiteral("warnings")] = QJsonValue();  // stored before warnings were computed
    json[QStringLiteral("overrides")] = c.overrides;
    cases.append(json);
  }
  QJsonObject json = provenanceJson(run.provenance);
  json[QStringLiteral("run_id")] = static_cast<qint64>(run.id);
  json[QStringLiteral("study")] = run.study;
  json[QStringLiteral("seed")] = static_cast<qint64>(run.seed);
  json[QStringLiteral("status")] = run.status;
  json[QStringLiteral("source")] = run.source;
  json[QStringLiteral("study_document")] = run.document;
  json[QStringLiteral("measurement")] = run.measurement.isEmpty() ? QJsonValue() : QJsonValue(run.measurement);
  json[QStringLiteral("merged_from")] = run.mergedFrom > 0 ? QJsonValue(run.mergedFrom) : QJsonValue();
  json[QStringLiteral("cases")] = cases;
  return json;
}

/// The width runs list keeps its lines within (without --wide).
constexpr qsizetype kListWidth = 120;

/// The cases' max_abs_error as runs list shows them in `width` characters (< 0: all of them):
/// every case when they fit, else the count with the best and the worst.
QString headlineText(const std::vector<std::pair<QString, double>>& headline, qsizetype width) {
  QStringList all;
  for (const auto& [label, value] : headline) all << QStringLiteral("%1 %2").arg(label, valueText(value));
  const QString full = all.join(QStringLiteral(", "));
  if (width < 0 || full.size() <= width) return full;
  const std::pair<QString, double>* best = nullptr;
  const std::pair<QString, double>* worst = nullptr;
  int missing = 0;
  for (const auto& entry : headline) {
    if (!std::isfinite(entry.second)) {
      ++missing;
      continue;
    }
    if (!best || entry.second < best->second) best = &entry;
    if (!worst || entry.second > worst->second) worst = &entry;
  }
  const QString count = QStringLiteral("%1 cases").arg(headline.size()) +
                        (missing > 0 ? QStringLiteral(" (%1 without a value)").arg(missing) : QString());
  if (!best) return count;
  // The first form that fits; then the shortest with its labels cut, longest first.
  const QString b = valueText(best->second), w = valueText(worst->second);
  const QStringList forms{
      QStringLiteral("%1: best %2 (%3), worst %4 (%5)").arg(count, b, best->first, w, worst->first),
      QStringLiteral("%1: %2 (%3) .. %4 (%5)").arg(count, b, best->first, w, worst->first),
  };
  for (const QString& form : forms)
    if (form.size() <= width) return form;
  QString bestLabel = best->first, worstLabel = worst->first;
  const auto shortest = [&] {
    return QStringLiteral("%1: %2 (%3) .. %4 (%5)").arg(QString::number(headline.size()), b, bestLabel, w, worstLabel);
  };
  while (shortest().size() > width && (bestLabel.size() > 4 || worstLabel.size() > 4)) {
    QString& longer = bestLabel.size() >= worstLabel.size() ? bestLabel : worstLabel;
    longer = longer.left(std::max<qsizetype>(1, longer.size() - 4)) + QStringLiteral("...");
  }
  return shortest().size() <= width ? shortest() : QStringLiteral("%1: %2 .. %3").arg(QString::number(headline.size()), b, w);
}

int listCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("study"), QStringLiteral("only runs of this study"), QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("since"), QStringLiteral("only runs started since"), QStringLiteral("DATE")});
  parser.addOption({QStringLiteral("limit"), QStringLiteral("at most N runs"), QStringLiteral("N")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("wide"), QStringLiteral("every case's max_abs_error, however long the line")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (!rest.isEmpty()) throw UsageError{QStringLiteral("runs list: expected no argument, got '%1'").arg(rest.join(QLatin1Char(' ')))};
  RunFilter filter;
  if (parser.isSet(QStringLiteral("study"))) filter.study = parser.value(QStringLiteral("study"));
  if (parser.isSet(QStringLiteral("since"))) filter.since = sinceOption(parser.value(QStringLiteral("since")));
  if (parser.isSet(QStringLiteral("limit"))) {
    const std::int64_t limit = positiveInteger(parser.value(QStringLiteral("limit")), QStringLiteral("--limit"));
    // Larger limits than there can be runs mean "all of them".
    filter.limit = static_cast<int>(std::min<std::int64_t>(limit, std::numeric_limits<int>::max()));
  }
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  const std::vector<RunListing> runs = db.listRuns(filter);
  if (parser.isSet(QStringLiteral("json"))) {
    QJsonArray array;
    for (const RunListing& run : runs) {
      QJsonArray cases;
      for (const auto& [label, value] : run.headline)
        cases.append(QJsonObject{{QStringLiteral("label"), label}, {QStringLiteral("max_abs_error"), jsonNumber(value)}});
      array.append(QJsonObject{{QStringLiteral("run_id"), static_cast<qint64>(run.id)},
                               {QStringLiteral("started_at"), run.started.toUTC().toString(Qt::ISODateWithMs)},
                               {QStringLiteral("study"), run.study},
                               {QStringLiteral("seed"), static_cast<qint64>(run.seed)},
                               {QStringLiteral("status"), run.status},
                               {QStringLiteral("cases"), cases}});
    }
    writeJson(QJsonObject{{QStringLiteral("runs"), array}});
    return kSuccess;
  }
  const bool wide = parser.isSet(QStringLiteral("wide"));
  QString text = QStringLiteral("%1  %2  %3  %4  %5  %6\n")
                     .arg(QStringLiteral("id"), 5)
                     .arg(QStringLiteral("started (UTC)"), -19)
                     .arg(QStringLiteral("study"), -20)
                     .arg(QStringLiteral("seed"), 5)
                     .arg(QStringLiteral("status"), -6)
                     .arg(QStringLiteral("max_abs_error per case"));
  for (const RunListing& run : runs) {
    const QString study = wide || run.study.size() <= 20 ? run.study : run.study.left(17) + QStringLiteral("...");
    text += QStringLiteral("%1  %2  %3  %4  %5  %6\n")
                .arg(run.id, 5)
                .arg(whenText(run.started), -19)
                .arg(study, -20)
                .arg(run.seed, 5)
                .arg(run.status, -6)
                .arg(headlineText(run.headline, wide ? -1 : kListWidth - 65));
  }
  if (runs.empty()) text += QStringLiteral("(no runs)\n");
  writeOut(text);
  return kSuccess;
}

int showCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  parser.addOption({QStringLiteral("study"), QStringLiteral("the resolved study alone, a study file that replays the run")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (rest.size() != 1) throw UsageError{QStringLiteral("runs show: expected one run id, got %1 arguments").arg(rest.size())};
  const std::int64_t id = positiveInteger(rest[0], QStringLiteral("runs show"));
  if (parser.isSet(QStringLiteral("study")) && parser.isSet(QStringLiteral("json")))
    throw UsageError{QStringLiteral("runs show: --study and --json: expected one of them (--study prints the study file, which is JSON)")};
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  const StoredRun run = db.loadRun(id, false);
  if (parser.isSet(QStringLiteral("study"))) {
    writeOut(readableJson(run.document));
    return kSuccess;
  }
  if (parser.isSet(QStringLiteral("json"))) {
    writeJson(QJsonObject{{QStringLiteral("run"), storedRunJson(run)}});
    return kSuccess;
  }
  const RunProvenance& p = run.provenance;
  QString text = QStringLiteral("run %1: %2, seed %3, %4 (%5)\n").arg(run.id).arg(run.study).arg(run.seed).arg(run.status, run.source);
  text += QStringLiteral("  started %1 UTC, wall %2 s, compute %3 s on %4 thread(s)\n")
              .arg(whenText(p.started))
              .arg(p.wallSeconds, 0, 'f', 3)
              .arg(p.computeSeconds, 0, 'f', 3)
              .arg(p.threads);
  text += QStringLiteral("  command: %1\n").arg(p.command);
  if (run.mergedFrom > 0) text += QStringLiteral("  merged from %1 shards\n").arg(run.mergedFrom);
  text += QStringLiteral("  code %1%2; Eigen %3, Qt %4, SQLite %5, %6; host %7\n")
              .arg(p.codeVersion, p.codeDirty ? QStringLiteral(" (uncommitted changes)") : QString(), p.eigenVersion,
                   p.qtVersion, p.sqliteVersion, p.compiler, p.host);
  for (const StoredCase& c : run.cases) {
    const CaseResult& r = c.result;
    const QString status = QString::fromUtf8(statusName(r.status));
    const QString overrides = QString::fromUtf8(QJsonDocument(c.overrides).toJson(QJsonDocument::Compact));
    if (r.method != Method::koopman) {
      text += QStringLiteral("  case %1 %2: %3, %4 (model-based baseline, no identification)\n")
                  .arg(QString::fromStdString(r.label), overrides, QString::fromUtf8(methodName(r.method)), status);
    } else {
      text += QStringLiteral("  case %1 %2: %3, %4, %5 design, %6 experiments, rank %7 of %8 (threshold %9), residual %10%11\n")
                  .arg(QString::fromStdString(r.label), overrides, QString::fromUtf8(methodName(r.method)), status,
                       QString::fromUtf8(designName(r.design)))
                  .arg(r.experiments)
                  .arg(r.fit.rank)
                  .arg(r.fit.singularValues.size())
                  .arg(r.fit.threshold)
                  .arg(valueText(r.fit.residual),
                       r.fit.lambda > 0.0 ? QStringLiteral(", ridge lambda %1").arg(valueText(r.fit.lambda)) : QString());
      QStringList k, sv;
      for (Eigen::Index i = 0; i < r.fit.K.size(); ++i) k << QString::number(r.fit.K(i), 'g', 6);
      for (Eigen::Index i = 0; i < r.fit.singularValues.size(); ++i) sv << QString::number(r.fit.singularValues(i), 'g', 4);
      text += QStringLiteral("    K: %1\n    singular values: %2\n").arg(k.join(QStringLiteral(" ")), sv.join(QStringLiteral(" ")));
    }
    if (r.tracking.metrics) {
      QStringList metrics;
      for (const MetricField& field : kTrackingMetrics)
        metrics << QStringLiteral("%1 %2").arg(QLatin1String(field.name), valueText((*r.tracking.metrics).*field.value));
      text += QStringLiteral("    %1\n").arg(metrics.join(QStringLiteral(", ")));
    } else {
      text += QStringLiteral("    diverged at t = %1\n").arg(r.tracking.divergedAt);
    }
    if (!c.diagnosed) text += QStringLiteral("    warnings: not computed (stored in a database of schema 3 or older, before koopinv computed them)\n");
    for (const Warning& w : r.warnings)
      text += QStringLiteral("    warning [%1]: %2\n").arg(QString::fromStdString(w.code), QString::fromStdString(w.message));
  }
  text += QStringLiteral("  the resolved study, a study file that replays the run: koopinv runs show %1 --study\n").arg(run.id);
  writeOut(text);
  return kSuccess;
}

/// The leaves that differ between a and b, as {"path", "a", "b"}.
QJsonArray differences(const QJsonObject& a, const QJsonObject& b) {
  const std::vector<std::pair<QString, QJsonValue>> left = jsonLeaves(a, true), right = jsonLeaves(b, true);
  const std::pair<QJsonValue, QJsonValue> absent{QJsonValue(QJsonValue::Undefined), QJsonValue(QJsonValue::Undefined)};
  std::map<QString, std::pair<QJsonValue, QJsonValue>> all;
  for (const auto& [path, value] : left) all.emplace(path, absent).first->second.first = value;
  for (const auto& [path, value] : right) all.emplace(path, absent).first->second.second = value;
  QJsonArray result;
  for (const auto& [path, values] : all) {
    if (values.first == values.second) continue;
    result.append(QJsonObject{{QStringLiteral("path"), path},
                              {QStringLiteral("a"), values.first.isUndefined() ? QJsonValue() : values.first},
                              {QStringLiteral("b"), values.second.isUndefined() ? QJsonValue() : values.second},
                              {QStringLiteral("a_text"), shownJson(values.first)},
                              {QStringLiteral("b_text"), shownJson(values.second)}});
  }
  return result;
}

int diffCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("json"), QStringLiteral("machine-readable output")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (rest.size() != 2) throw UsageError{QStringLiteral("runs diff: expected two run ids, got %1 arguments").arg(rest.size())};
  const std::int64_t idA = positiveInteger(rest[0], QStringLiteral("runs diff"));
  const std::int64_t idB = positiveInteger(rest[1], QStringLiteral("runs diff"));
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  const StoredRun a = db.loadRun(idA, false);
  const StoredRun b = db.loadRun(idB, false);

  // Each study read back and resolved by this koopinv: the fields a newer schema fills in with
  // their defaults (an older run's design, method, training reference) are no difference, and
  // neither is how a report presents the study (its "report" member).
  const auto resolved = [](const StoredRun& run) {
    try {
      return parseStudy(QJsonDocument(run.document).toJson(), QStringLiteral("run %1").arg(run.id)).resolved;
    } catch (const InputError&) {
      return run.document;  // as stored, when this koopinv cannot read it
    }
  };
  QJsonObject parametersA = withoutPresentation(resolved(a)), parametersB = withoutPresentation(resolved(b));
  parametersA[QStringLiteral("seed")] = static_cast<qint64>(a.seed);
  parametersB[QStringLiteral("seed")] = static_cast<qint64>(b.seed);
  const QJsonArray parameters = differences(parametersA, parametersB);
  QJsonObject environmentA = provenanceJson(a.provenance), environmentB = provenanceJson(b.provenance);
  for (const char* key : {"started_at", "finished_at", "wall_seconds", "compute_seconds", "command"}) {
    environmentA.remove(QLatin1String(key));
    environmentB.remove(QLatin1String(key));
  }
  const QJsonArray environment = differences(environmentA, environmentB);

  // Metrics side by side, cases matched by label, in the order of run A then the new ones of B.
  std::vector<QString> labels;
  std::map<QString, const CaseResult*> casesA, casesB;
  for (const StoredCase& c : a.cases) {
    labels.push_back(QString::fromStdString(c.result.label));
    casesA[labels.back()] = &c.result;
  }
  for (const StoredCase& c : b.cases) {
    const QString label = QString::fromStdString(c.result.label);
    if (!casesA.count(label)) labels.push_back(label);
    casesB[label] = &c.result;
  }
  const auto metricOf = [](const std::map<QString, const CaseResult*>& cases, const QString& label, const MetricField& field) {
    const auto it = cases.find(label);
    if (it == cases.end() || !it->second->tracking.metrics) return std::nan("");
    return (*it->second->tracking.metrics).*field.value;
  };
  QJsonArray metrics;
  for (const QString& label : labels) {
    for (const MetricField& field : kTrackingMetrics) {
      const double va = metricOf(casesA, label, field), vb = metricOf(casesB, label, field);
      metrics.append(QJsonObject{{QStringLiteral("case"), label},
                                 {QStringLiteral("name"), QLatin1String(field.name)},
                                 {QStringLiteral("a"), jsonNumber(va)},
                                 {QStringLiteral("b"), jsonNumber(vb)},
                                 {QStringLiteral("change"), jsonNumber(vb - va)},
                                 {QStringLiteral("ratio"), jsonNumber(va != 0.0 ? vb / va : std::nan(""))}});
    }
  }

  // Differences found (exit 1): a parameter, or a metric that is not the same number. The code
  // and environment alone are no difference of the results; nor is an input metric that one run
  // lacks because it was stored before koopinv computed the input's metrics (null there).
  const auto unrecorded = [](const QJsonValue& row) {
    const QString name = row[QStringLiteral("name")].toString();
    return (name == QLatin1String("max_abs_u") || name == QLatin1String("max_abs_du_dt")) &&
           row[QStringLiteral("a")].isNull() != row[QStringLiteral("b")].isNull();
  };
  bool metricsDiffer = false;
  for (const QJsonValue& row : metrics) metricsDiffer = metricsDiffer || (row[QStringLiteral("a")] != row[QStringLiteral("b")] && !unrecorded(row));
  const int exitCode = !parameters.isEmpty() || metricsDiffer ? kDifferences : kSuccess;

  if (parser.isSet(QStringLiteral("json"))) {
    const auto strip = [](QJsonArray rows) {
      for (qsizetype i = 0; i < rows.size(); ++i) {
        QJsonObject row = rows[i].toObject();
        row.remove(QStringLiteral("a_text"));
        row.remove(QStringLiteral("b_text"));
        rows[i] = row;
      }
      return rows;
    };
    writeJson(QJsonObject{{QStringLiteral("a"), static_cast<qint64>(idA)},
                          {QStringLiteral("b"), static_cast<qint64>(idB)},
                          {QStringLiteral("parameters"), strip(parameters)},
                          {QStringLiteral("environment"), strip(environment)},
                          {QStringLiteral("metrics"), metrics}});
    return exitCode;
  }
  QString text = QStringLiteral("runs %1 (%2, seed %3) and %4 (%5, seed %6)\n").arg(idA).arg(a.study).arg(a.seed).arg(idB).arg(b.study).arg(b.seed);
  const auto listDifferences = [&](const QString& title, const QJsonArray& rows) {
    text += title + (rows.isEmpty() ? QStringLiteral(": none\n") : QStringLiteral(":\n"));
    for (const QJsonValue& row : rows) {
      const QJsonObject r = row.toObject();
      text += QStringLiteral("  %1: %2 -> %3\n").arg(r[QStringLiteral("path")].toString(), r[QStringLiteral("a_text")].toString(),
                                                    r[QStringLiteral("b_text")].toString());
    }
  };
  listDifferences(QStringLiteral("parameters that differ"), parameters);
  listDifferences(QStringLiteral("code and environment that differ"), environment);
  text += QStringLiteral("metrics:\n  %1  %2  %3  %4  %5\n")
              .arg(QStringLiteral("case"), -12)
              .arg(QStringLiteral("metric"), -21)
              .arg(QStringLiteral("run %1").arg(idA), 11)
              .arg(QStringLiteral("run %1").arg(idB), 11)
              .arg(QStringLiteral("change"));
  for (const QJsonValue& row : metrics) {
    const QJsonObject r = row.toObject();
    const double va = r[QStringLiteral("a")].isNull() ? std::nan("") : r[QStringLiteral("a")].toDouble();
    const double vb = r[QStringLiteral("b")].isNull() ? std::nan("") : r[QStringLiteral("b")].toDouble();
    QString change = QStringLiteral("n/a");
    if (std::isfinite(va) && std::isfinite(vb)) {
      change = QStringLiteral("%1%2").arg(vb - va >= 0 ? QStringLiteral("+") : QString(), QString::number(vb - va, 'g', 3));
      if (va != 0.0) change += QStringLiteral(" (x%1)").arg(QString::number(vb / va, 'g', 3));
    }
    text += QStringLiteral("  %1  %2  %3  %4  %5\n")
                .arg(r[QStringLiteral("case")].toString(), -12)
                .arg(r[QStringLiteral("name")].toString(), -21)
                .arg(valueText(va), 11)
                .arg(valueText(vb), 11)
                .arg(change);
  }
  writeOut(text);
  return exitCode;
}

QString csvNumber(double value) { return QString::number(value, 'g', 17); }

int exportCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.addOption({QStringLiteral("case"), QStringLiteral("only this case"), QStringLiteral("LABEL")});
  parser.addOption({QStringLiteral("format"), QStringLiteral("csv or json"), QStringLiteral("FORMAT"), QStringLiteral("csv")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")}, QStringLiteral("write to FILE"), QStringLiteral("FILE")});
  const QStringList rest = parseSubcommand(parser, arguments);
  if (rest.size() != 1) throw UsageError{QStringLiteral("runs export: expected one run id, got %1 arguments").arg(rest.size())};
  const std::int64_t id = positiveInteger(rest[0], QStringLiteral("runs export"));
  const QString format = parser.value(QStringLiteral("format"));
  if (format != QStringLiteral("csv") && format != QStringLiteral("json"))
    throw UsageError{QStringLiteral("--format: expected csv or json, got '%1'").arg(format)};
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  const StoredRun run = db.loadRun(id, true);

  std::vector<const StoredCase*> cases;
  QStringList labels;
  for (const StoredCase& c : run.cases) {
    labels << QString::fromStdString(c.result.label);
    if (!parser.isSet(QStringLiteral("case")) || labels.back() == parser.value(QStringLiteral("case"))) cases.push_back(&c);
  }
  if (cases.empty())
    throw InputError(QStringLiteral("--case"), QStringLiteral("no case '%1' in run %2 (its cases: %3)")
                                                   .arg(parser.value(QStringLiteral("case")))
                                                   .arg(id)
                                                   .arg(labels.join(QStringLiteral(", "))));
  const bool withLabel = !parser.isSet(QStringLiteral("case"));

  QByteArray bytes;
  if (format == QStringLiteral("csv")) {
    QStringList header;
    if (withLabel) header << QStringLiteral("case");
    for (const SeriesField& field : kTrackingSeries) header << QLatin1String(field.name);
    QString text = header.join(QLatin1Char(',')) + QLatin1Char('\n');
    for (const StoredCase* c : cases) {
      const Tracking& t = c->result.tracking;
      // A label with a comma or a quote is quoted, CSV-style.
      QString label = QString::fromStdString(c->result.label);
      if (label.contains(QLatin1Char(',')) || label.contains(QLatin1Char('"')))
        label = QLatin1Char('"') + label.replace(QLatin1Char('"'), QStringLiteral("\"\"")) + QLatin1Char('"');
      for (Eigen::Index k = 0; k < t.t.size(); ++k) {
        QStringList row;
        if (withLabel) row << label;
        for (const SeriesField& field : kTrackingSeries) row << csvNumber((t.*field.values)(k));
        text += row.join(QLatin1Char(',')) + QLatin1Char('\n');
      }
    }
    bytes = text.toUtf8();
  } else {
    QJsonArray array;
    for (const StoredCase* c : cases) {
      QJsonObject json{{QStringLiteral("label"), QString::fromStdString(c->result.label)}};
      for (const SeriesField& field : kTrackingSeries) {
        QJsonArray values;
        const Eigen::RowVectorXd& series = c->result.tracking.*field.values;
        for (Eigen::Index k = 0; k < series.size(); ++k) values.append(jsonNumber(series(k)));
        json[QLatin1String(field.name)] = values;
      }
      array.append(json);
    }
    bytes = QJsonDocument(QJsonObject{{QStringLiteral("run_id"), static_cast<qint64>(id)},
                                      {QStringLiteral("study"), run.study},
                                      {QStringLiteral("cases"), array}})
                .toJson(QJsonDocument::Compact);
  }
  if (!parser.isSet(QStringLiteral("output"))) {
    writeOut(QString::fromUtf8(bytes));
    return kSuccess;
  }
  // Written whole or not at all.
  const QString path = parser.value(QStringLiteral("output"));
  writeWholeFile(path, bytes, QStringLiteral("-o"));
  writeErr(QStringLiteral("koopinv: wrote %1\n").arg(path));
  return kSuccess;
}

int deleteCommand(const QStringList& arguments) {
  QCommandLineParser parser;
  const QStringList rest = parseSubcommand(parser, arguments);
  if (rest.isEmpty()) throw UsageError{QStringLiteral("runs delete: expected one or more run ids, got none")};
  std::vector<std::int64_t> ids;
  for (const QString& word : rest) ids.push_back(positiveInteger(word, QStringLiteral("runs delete")));
  RunDatabase db(databasePath(parser), RunDatabase::Access::existing);
  db.deleteRuns(ids);
  for (const std::int64_t id : ids) writeOut(QStringLiteral("deleted run %1\n").arg(id));
  return kSuccess;
}

}  // namespace

int runsCommand(const QStringList& arguments) {
  const QString sub = arguments.value(1);
  if (sub == QStringLiteral("--help") || sub == QStringLiteral("-h") || sub.isEmpty()) {
    writeOut(kRunsUsage);
    return sub.isEmpty() ? kInvalidInput : kSuccess;
  }
  // koopinv runs SUB --help: the usage of every runs command, before SUB reads its arguments.
  if (arguments.contains(QStringLiteral("--help")) || arguments.contains(QStringLiteral("-h"))) {
    writeOut(kRunsUsage);
    return kSuccess;
  }
  if (sub == QStringLiteral("list")) return listCommand(arguments);
  if (sub == QStringLiteral("show")) return showCommand(arguments);
  if (sub == QStringLiteral("diff")) return diffCommand(arguments);
  if (sub == QStringLiteral("export")) return exportCommand(arguments);
  if (sub == QStringLiteral("delete")) return deleteCommand(arguments);
  const std::optional<QString> closest =
      closestName(sub, {QStringLiteral("list"), QStringLiteral("show"), QStringLiteral("diff"), QStringLiteral("export"), QStringLiteral("delete")});
  throw UsageError{QStringLiteral("runs: unknown command '%1'%2 (expected list, show, diff, export or delete)")
                       .arg(sub, closest ? QStringLiteral("; did you mean '%1'?").arg(*closest) : QString())};
}

}  // namespace koopinv::app
