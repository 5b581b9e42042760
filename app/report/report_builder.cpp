// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/report/report_builder.h"

#include <set>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>

#include "app/report/render_module_loader.h"
#include "app/report/report_folder.h"
#include "app/study/builtin_studies.h"
#include "common/json_text.h"
#include "app/study/study_file.h"
#include "common/version.h"

namespace koopinv::app {
namespace {

/// A folder as a shell reads it: quoted when it holds anything but letters, digits and ./_-.
QString shellWord(const QString& path) {
  static const QRegularExpression plain(QStringLiteral("^[A-Za-z0-9_./-]+$"));
  if (plain.match(path).hasMatch()) return path;
  return QLatin1Char('\'') + QString(path).replace(QLatin1Char('\''), QStringLiteral("'\\''")) + QLatin1Char('\'');
}

/// The measurement of a run of koopinv identify (app/cli/identify_command.cpp), as the report shows it.
reports::Measurement measurementOf(const QJsonObject& stored) {
  reports::Measurement m;
  m.plan = stored[QStringLiteral("plan")].toString();
  m.measured = stored[QStringLiteral("measured")].toString();
  m.interpolated = stored[QStringLiteral("interpolated")].toBool();
  m.files = static_cast<int>(stored[QStringLiteral("files")].toArray().size());
  const QJsonObject manifest = stored[QStringLiteral("manifest")].toObject();
  m.experiments = static_cast<int>(manifest[QStringLiteral("experiments")].toArray().size());
  m.repetitions = manifest[QStringLiteral("repetitions")].toInt(1);
  return m;
}

/// The "report" member in its explicit form (app/study/report_section.h) as the report draws it.
reports::StudyPresentation presentationOf(const QJsonObject& section) {
  reports::StudyPresentation p;
  const QJsonObject captions = section[QStringLiteral("captions")].toObject();
  p.trackingCaption = captions[QStringLiteral("tracking")].toString();
  p.errorCaption = captions[QStringLiteral("error")].toString();
  p.monteCarloCaption = captions[QStringLiteral("monte-carlo")].toString();
  const QJsonObject claim = section[QStringLiteral("claim")].toObject();
  const QString kind = claim[QStringLiteral("kind")].toString();
  using Claim = reports::StudyPresentation::Claim;
  p.claim = kind == QStringLiteral("max-error")                ? Claim::maxError
            : kind == QStringLiteral("relative-bound")         ? Claim::relativeBound
            : kind == QStringLiteral("falls-with-repetitions") ? Claim::fallsWithRepetitions
                                                               : Claim::none;
  p.bound = claim[QStringLiteral("bound")].toDouble();
  p.claimText = claim[QStringLiteral("text")].toString();
  p.claimHeading = claim[QStringLiteral("heading")].toString();
  p.note = section[QStringLiteral("note")].toString();
  return p;
}

/// The "report" member a stored run is drawn with: its study document's. A run of a built-in
/// study stored before studies had the member has none: it takes the member of the built-in
/// study of its name, so it is drawn as it was (the paper's captions and claims). A study file of
/// the user's without the member has none.
QJsonObject reportSectionOf(const StoredRun& stored, const LoadedStudy& loaded) {
  if (stored.document.contains(QStringLiteral("report")) || stored.source != QStringLiteral("built-in")) return loaded.report;
  if (const std::optional<QByteArray> text = builtinStudyText(stored.study))
    return parseStudy(*text, QStringLiteral("built-in")).report;
  return {};
}

reports::ReportRun reportRun(const StoredRun& stored) {
  reports::ReportRun run;
  run.id = stored.id;
  run.study = stored.study;
  run.source = stored.source;
  run.seed = stored.seed;
  run.provenance = stored.provenance;
  if (!stored.measurement.isEmpty()) {
    // Identified from measured files: replayed from the same files, not by a simulation.
    run.measurement = measurementOf(stored.measurement);
    run.replay = QStringLiteral("koopinv identify %1 --measured %2%3")
                     .arg(shellWord(run.measurement->plan), shellWord(run.measurement->measured),
                          run.measurement->interpolated ? QStringLiteral(" --interpolate") : QString());
  } else {
    const QString study = stored.source == QStringLiteral("built-in") ? stored.study : stored.source;
    run.replay = QStringLiteral("koopinv run %1 --seed %2").arg(study).arg(stored.seed);
  }
  // The stored study, read back: the cases exactly as they were run.
  const LoadedStudy loaded = parseStudy(QJsonDocument(stored.document).toJson(), QStringLiteral("run %1").arg(stored.id));
  run.description = QString::fromStdString(loaded.study.description);
  run.presentation = presentationOf(reportSectionOf(stored, loaded));
  // One spec per stored entry: a case with test references has one entry per reference.
  for (const CaseSpec& spec : loaded.study.cases)
    for (std::size_t q = 0; q < testReferences(spec).size(); ++q) run.specs.push_back(entrySpec(spec, q));
  QJsonObject settings = stored.document;
  settings.remove(QStringLiteral("name"));
  settings.remove(QStringLiteral("description"));
  settings.remove(QStringLiteral("report"));  // how the report presents the study, not a setting
  // A training reference that is the study's reference is said once.
  QJsonObject identification = settings[QStringLiteral("identification")].toObject();
  if (identification[QStringLiteral("reference")] == settings[QStringLiteral("reference")]) {
    identification.remove(QStringLiteral("reference"));
    settings[QStringLiteral("identification")] = identification;
  }
  for (const auto& [path, value] : jsonLeaves(settings, false)) run.settings.emplace_back(path, compactJson(value));
  for (const StoredCase& c : stored.cases) {
    run.results.push_back(c.result);
    run.diagnosed.push_back(c.diagnosed);
  }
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
  report.software = softwareName();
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

QString reportStem(const reports::Report& report) {
  return QStringLiteral("%1-%2").arg(report.name).arg(report.runs.front().id);
}

QString renderStoredReport(RunDatabase& database, const std::vector<std::int64_t>& ids, const QString& out,
                           reports::FigureFormats formats, bool force) {
  const reports::Report report = reportFromDatabase(database, ids);
  const QString folder = reportFolder(out, reportStem(report), force);
  const QStringList files = publishReportFolder(
      folder, force, [&](const QString& directory) { return renderModule().renderReport(report, directory, formats); });
  return formats == reports::FigureFormats::png ? folder : files.front();
}

}  // namespace koopinv::app
