// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/report_builder.h"

#include <set>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>

#include "app/builtin_studies.h"
#include "app/json_values.h"
#include "app/study_file.h"
#include "koopinv_version.h"

namespace koopinv::app {
namespace {

reports::ReportRun reportRun(const StoredRun& stored) {
  reports::ReportRun run;
  run.id = stored.id;
  run.study = stored.study;
  run.source = stored.source;
  run.seed = stored.seed;
  const RunProvenance& p = stored.provenance;
  run.command = p.command;
  const QString study = stored.source == QStringLiteral("built-in") ? stored.study : stored.source;
  run.replay = QStringLiteral("koopinv run %1 --seed %2").arg(study).arg(stored.seed);
  run.started = p.started;
  run.finished = p.finished;
  run.wallSeconds = p.wallSeconds;
  run.computeSeconds = p.computeSeconds;
  run.threads = p.threads;
  run.codeVersion = p.codeVersion;
  run.codeDirty = p.codeDirty;
  run.eigenVersion = p.eigenVersion;
  run.qtVersion = p.qtVersion;
  run.sqliteVersion = p.sqliteVersion;
  run.compiler = p.compiler;
  run.host = p.host;
  // The stored study, read back: the cases exactly as they were run.
  const LoadedStudy loaded = parseStudy(QJsonDocument(stored.document).toJson(), QStringLiteral("run %1").arg(stored.id));
  run.description = QString::fromStdString(loaded.study.description);
  // One spec per stored entry: a case with test references has one entry per reference.
  for (const CaseSpec& spec : loaded.study.cases)
    for (std::size_t q = 0; q < testReferences(spec).size(); ++q) run.specs.push_back(entrySpec(spec, q));
  QJsonObject settings = stored.document;
  settings.remove(QStringLiteral("name"));
  settings.remove(QStringLiteral("description"));
  // A training reference that is the study's reference is said once.
  QJsonObject identification = settings[QStringLiteral("identification")].toObject();
  if (identification[QStringLiteral("reference")] == settings[QStringLiteral("reference")]) {
    identification.remove(QStringLiteral("reference"));
    settings[QStringLiteral("identification")] = identification;
  }
  for (const auto& [path, value] : jsonLeaves(settings, false)) run.settings.emplace_back(path, compactJson(value));
  for (const StoredCase& c : stored.cases) run.results.push_back(c.result);
  if (run.specs.size() != run.results.size())
    throw InputError(QStringLiteral("run %1").arg(stored.id),
                     QStringLiteral("the stored study has %1 entries but the run stores %2; the database was changed by hand")
                         .arg(run.specs.size())
                         .arg(run.results.size()));
  return run;
}

}  // namespace

reports::Report reportFromDatabase(RunDatabase& database, const std::vector<std::int64_t>& ids) {
  reports::Report report;
  report.databasePath = database.path();
  report.software = QStringLiteral("koopinv %1 (%2)").arg(QStringLiteral(KOOPINV_VERSION), QStringLiteral(KOOPINV_GIT_DESCRIBE));
  std::set<QString> studies;
  for (const std::int64_t id : ids) {
    report.runs.push_back(reportRun(database.loadRun(id, true)));
    studies.insert(report.runs.back().study);
  }
  const QStringList paper = expandStudyName(QStringLiteral("paper"));
  const bool allPaper = std::all_of(studies.begin(), studies.end(), [&](const QString& s) { return paper.contains(s); });
  report.name = studies.size() > 1 && allPaper ? QStringLiteral("paper") : report.runs.front().study;
  return report;
}

QString reportDirectory(const QString& out, const reports::Report& report) {
  return QDir(out).filePath(QStringLiteral("%1-%2").arg(report.name).arg(report.runs.front().id));
}

}  // namespace koopinv::app
