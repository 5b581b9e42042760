// SPDX-License-Identifier: GPL-3.0-or-later
// The results pages: the identification and tracking metrics of every listed entry, against the
// study's claim, and the spread over seeds.

#include "reports/pages/pages.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <QStringList>

#include "reports/pages/html.h"

namespace koopinv::reports::pages {
namespace {

/// The claim of entry i's study (its "report" member, StudyPresentation), and whether the run
/// meets it.
std::pair<QString, QString> claimOf(const ReportRun& run, std::size_t i) {
  const CaseResult& r = run.results[i];
  if (!r.tracking.metrics) return {QStringLiteral("-"), QStringLiteral("diverged")};
  const TrackingMetrics& m = *r.tracking.metrics;
  const StudyPresentation& p = run.presentation;
  const QString claim = esc(p.claimText);
  switch (p.claim) {
    case StudyPresentation::Claim::none:
      break;
    case StudyPresentation::Claim::maxError:
      return {claim, m.maxAbsError <= p.bound ? QStringLiteral("holds") : QStringLiteral("fails")};
    case StudyPresentation::Claim::relativeBound: {
      const double bound = p.bound * maxAbsDesired(r);
      const auto verdict = [&](double value) { return value < bound ? QStringLiteral("yes") : QStringLiteral("no"); };
      return {claim, QStringLiteral("samples %1, noise-free %2, grid %3")
                         .arg(verdict(m.sampleMaxAbsError), verdict(m.cleanMaxAbsError), verdict(m.maxAbsError))};
    }
    case StudyPresentation::Claim::fallsWithRepetitions:
      if (i > 0 && run.results[i - 1].tracking.metrics) {
        const double before = run.results[i - 1].tracking.metrics->maxAbsError;
        return {claim, m.maxAbsError < before ? QStringLiteral("holds against the previous M") : QStringLiteral("not for this seed")};
      }
      return {claim, QStringLiteral("-")};
  }
  return {QStringLiteral("-"), QStringLiteral("-")};
}

/// The heading of the claims column: the one heading of the studies with a claim, else
/// "claim"; empty when no study of the report has a claim (the columns are left out).
QString claimHeading(const Report& report) {
  QStringList headings;
  for (const ReportRun& run : report.runs)
    if (run.presentation.claim != StudyPresentation::Claim::none && !headings.contains(run.presentation.claimHeading))
      headings << run.presentation.claimHeading;
  if (headings.isEmpty()) return QString();
  return headings.size() == 1 ? headings.front() : QStringLiteral("claim");
}

/// A study with more entries than this over several runs lists its first run in the tables.
constexpr std::size_t kMostTableEntries = 40;

/// How the tables of every entry show a study's runs (report.h).
enum class Listing {
  everyEntry,  ///< a row per entry of every run
  firstRun,    ///< the entries of the study's first run in the report
  perLevel     ///< a sweep over M over several runs: per noise level, the median over the runs per M
};

Listing listingOf(const Report& report, const QString& study) {
  const std::vector<const ReportRun*> runs = studyRuns(report, study);
  if (runs.size() < 2) return Listing::everyEntry;
  if (repetitionSweepOf(studyCases(report, study))) return Listing::perLevel;
  std::size_t entries = 0;
  for (const ReportRun* run : runs)
    for (const CaseResult& r : run->results) entries += !listedCases(*run) || hasSeries(r);
  return entries > kMostTableEntries ? Listing::firstRun : Listing::everyEntry;
}

/// Whether the tables of every entry list the entries of `run`.
bool listsEntries(const Report& report, const ReportRun& run, Listing listing) {
  if (listing == Listing::perLevel) return false;
  return listing == Listing::everyEntry || studyRuns(report, run.study).front() == &run;
}

/// What the tables leave out of a study, or nothing.
QString listingNote(const Report& report, const QString& study, Listing listing) {
  const std::vector<const ReportRun*> runs = studyRuns(report, study);
  std::size_t entries = 0;
  QStringList others;
  for (const ReportRun* run : runs) {
    entries += run->results.size();
    if (run != runs.front()) others << QString::number(run->id);
  }
  if (listing == Listing::perLevel)
    return QStringLiteral("%1: the %2 entries of its %3 runs (seeds) are summarised per noise level below, the median over the "
                          "runs for each M; every entry is in the database (koopinv runs show ID) and its error in the sidecar "
                          "of the noise-sweep figure")
        .arg(study)
        .arg(entries)
        .arg(runs.size());
  if (listing == Listing::firstRun)
    return QStringLiteral("%1: the tables list the entries of its first run, run %2; its other runs (%3) have the same cases, "
                          "summarised over the seeds below, and every entry is in the database (koopinv runs show ID)")
        .arg(study)
        .arg(runs.front()->id)
        .arg(others.join(QStringLiteral(", ")));
  return QString();
}

/// Per study and case, the metrics over the seeds of the report's runs (when a study has
/// several runs): single seeds vary a lot under noise, means do not.
QString seedSummary(const Report& report) {
  struct Key {
    QString study, label;
    bool operator<(const Key& o) const { return std::tie(study, label) < std::tie(o.study, o.label); }
  };
  std::map<Key, std::vector<const TrackingMetrics*>> byCase;
  std::vector<Key> order;
  std::map<QString, int> runsOf;
  for (const ReportRun& run : report.runs) {
    ++runsOf[run.study];
    for (const CaseResult& r : run.results) {
      const Key key{run.study, QString::fromStdString(r.label)};
      if (!byCase.count(key)) order.push_back(key);
      auto& list = byCase[key];
      if (r.tracking.metrics) list.push_back(&*r.tracking.metrics);
    }
  }
  QString rows;
  for (const Key& key : order) {
    if (runsOf[key.study] < 2 || listingOf(report, key.study) == Listing::perLevel) continue;  // summarised per level
    const auto& list = byCase[key];
    if (list.empty()) continue;
    const auto stats = [&](double TrackingMetrics::*field) {
      double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const TrackingMetrics* m : list) {
        sum += m->*field;
        lo = std::min(lo, m->*field);
        hi = std::max(hi, m->*field);
      }
      return QStringLiteral("%1 (%2 to %3)").arg(number(sum / static_cast<double>(list.size())), number(lo), number(hi));
    };
    rows += QStringLiteral("<tr><td>%1 / %2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td></tr>")
                .arg(esc(key.study), esc(key.label))
                .arg(list.size())
                .arg(stats(&TrackingMetrics::maxAbsError), stats(&TrackingMetrics::cleanMaxAbsError),
                     stats(&TrackingMetrics::sampleMaxAbsError));
  }
  if (rows.isEmpty()) return QString();
  return QStringLiteral("<h3>Over the seeds</h3><p>Mean (smallest to largest) over the runs of each study in this report.</p>"
                        "<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>study / case</th><th>runs</th>"
                        "<th>max |y - y_d|</th><th>max |C x - y_d|</th><th>at sample times</th></tr>%2</table>")
      .arg(QLatin1String(kTableStyle), rows);
}

/// The warnings beside the entries of the tables (CaseResult::warnings): each distinct warning
/// (code and message) is numbered W1, W2, ... as it is first shown, the cells name the numbers,
/// and the list under the tables says what they are.
class WarningMarkers {
 public:
  explicit WarningMarkers(const Report& report) {
    for (const ReportRun& run : report.runs)
      for (std::size_t i = 0; i < run.results.size(); ++i) shown_ = shown_ || !run.results[i].warnings.empty() || !diagnosed(run, i);
  }

  /// Whether the tables have a warnings column: some entry has warnings, or was stored before
  /// koopinv computed them.
  bool shown() const { return shown_; }

  /// The cell of the entries `entries` of `run` (one entry, or every entry of a case): their
  /// warnings' numbers; "not computed" for entries stored before koopinv computed warnings;
  /// empty for entries without warnings.
  QString cell(const ReportRun& run, const std::vector<std::size_t>& entries) {
    QStringList markers;
    bool unknown = false;
    for (const std::size_t i : entries) {
      unknown = unknown || !diagnosed(run, i);
      for (const Warning& w : run.results[i].warnings) {
        auto known = std::find_if(distinct_.begin(), distinct_.end(),
                                  [&](const Warning& d) { return d.code == w.code && d.message == w.message; });
        if (known == distinct_.end()) known = distinct_.insert(distinct_.end(), w);
        const QString marker = QStringLiteral("W%1").arg(known - distinct_.begin() + 1);
        if (!markers.contains(marker)) markers << marker;
      }
    }
    if (unknown) markers << QStringLiteral("not computed");
    return markers.join(QStringLiteral(", "));
  }

  /// The numbered warnings, and what "not computed" means when a cell said it.
  QString list(const Report& report) const {
    QString html;
    if (!distinct_.empty()) {
      html += QStringLiteral("<h3>Warnings</h3><p>Each warning once, numbered as in the warnings columns of the tables above "
                             "(<tt>koopinv runs show ID</tt> lists them per entry).</p><ul>");
      for (std::size_t k = 0; k < distinct_.size(); ++k)
        html += QStringLiteral("<li><b>W%1</b> [%2]: %3</li>")
                    .arg(k + 1)
                    .arg(esc(QString::fromStdString(distinct_[k].code)), esc(QString::fromStdString(distinct_[k].message)));
      html += QStringLiteral("</ul>");
    }
    QStringList old;
    for (const ReportRun& run : report.runs)
      for (std::size_t i = 0; i < run.results.size(); ++i)
        if (!diagnosed(run, i)) {
          old << QString::number(run.id);
          break;
        }
    if (!old.isEmpty())
      html += QStringLiteral("<p><i>Warnings not computed: run %1 %2 stored by a koopinv that did not compute warnings "
                             "(a database of schema 3 or older); %3 warnings are not known, not none.</i></p>")
                  .arg(old.join(QStringLiteral(", ")), old.size() > 1 ? QStringLiteral("were") : QStringLiteral("was"),
                       old.size() > 1 ? QStringLiteral("their") : QStringLiteral("its"));
    return html;
  }

 private:
  static bool diagnosed(const ReportRun& run, std::size_t i) { return i >= run.diagnosed.size() || run.diagnosed[i]; }

  bool shown_ = false;
  std::vector<Warning> distinct_;
};

/// The entries of `run` whose series store_series did not keep, said once per run (a run of
/// many entries says it in its listing note instead).
QString droppedSeriesNote(const ReportRun& run) {
  if (listedCases(run)) return QString();
  QStringList labels;
  for (const CaseResult& r : run.results)
    if (!hasSeries(r) && r.status != CaseStatus::identified) labels << QString::fromStdString(r.label);
  if (labels.isEmpty()) return QString();
  return QStringLiteral("run %1: the series of %2 were not stored (store_series), so their tracking and input figures are "
                        "not drawn; their metrics, max |u| and max |du/dt| included, are in the tables")
      .arg(run.id)
      .arg(labels.size() > 5 ? QStringLiteral("%1 of its %2 entries").arg(labels.size()).arg(run.results.size())
                             : QStringLiteral("%1 (%2)").arg(labels.size() == 1 ? QStringLiteral("the entry") : QStringLiteral("the entries"),
                                                               labels.join(QStringLiteral(", "))));
}

}  // namespace

QString resultsSection(const Report& report) {
  const QString heading = claimHeading(report);
  const bool claims = !heading.isEmpty();
  QString identification, metrics;  // the rows of the two tables
  QStringList omitted;
  WarningMarkers warnings(report);
  const auto warningCell = [&](const ReportRun& run, const std::vector<std::size_t>& entries) {
    return warnings.shown() ? QStringLiteral("<td>%1</td>").arg(warnings.cell(run, entries)) : QString();
  };
  std::set<QString> studies;
  for (const ReportRun& run : report.runs) {
    const Listing listing = listingOf(report, run.study);
    if (studies.insert(run.study).second) {
      if (const QString note = listingNote(report, run.study, listing); !note.isEmpty()) omitted << note;
      const std::size_t identified = identifiedEntries(run).size(), drawn = drawnIdentifications(run).size();
      if (drawn < identified) {
        QStringList labels;
        for (const std::size_t i : drawnIdentifications(run)) labels << identifiedLabel(run, i);
        omitted << QStringLiteral("run %1 has %2 identified cases; the identification figures show %3 of them, evenly spaced in "
                                  "the study's order (%4); the singular values and K of every case are in the database "
                                  "(koopinv runs show %1)")
                       .arg(run.id)
                       .arg(identified)
                       .arg(drawn)
                       .arg(labels.join(QStringLiteral(", ")));
      }
    }
    if (!listsEntries(report, run, listing)) continue;
    if (listedCases(run)) omitted << QStringLiteral("run %1 has %2 cases; the tables list those whose series were kept "
                                                    "(all are in the database: koopinv runs show %1)").arg(run.id).arg(run.results.size());
    if (const QString note = droppedSeriesNote(run); !note.isEmpty()) omitted << note;
    const bool perCase = hasTestReferences(run);  // K is the same in every entry of a case
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      const CaseResult& r = run.results[i];
      if (listedCases(run) && !hasSeries(r)) continue;
      if (perCase && i > 0 && r.caseLabel == run.results[i - 1].caseLabel) continue;
      const QString label = QString::fromStdString(perCase ? r.caseLabel : r.label);
      std::vector<std::size_t> entries{i};  // the case's entries, for its warnings
      while (perCase && entries.back() + 1 < run.results.size() && run.results[entries.back() + 1].caseLabel == r.caseLabel)
        entries.push_back(entries.back() + 1);
      if (r.method != Method::koopman) {
        identification += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td colspan=\"6\">%5: model-based, no identification</td>%6</tr>")
                              .arg(run.id)
                              .arg(esc(run.study))
                              .arg(run.seed)
                              .arg(esc(label), QString::fromLatin1(methodName(r.method)), warningCell(run, entries));
        continue;
      }
      const Eigen::VectorXd& s = r.fit.singularValues;
      identification += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6 of %7</td><td>%8</td>"
                                       "<td>%9</td><td>%10</td><td>%11</td>%12</tr>")
                            .arg(run.id)
                            .arg(esc(run.study))
                            .arg(run.seed)
                            .arg(esc(label))
                            .arg(r.experiments)
                            .arg(r.fit.rank)
                            .arg(s.size())
                            .arg(number(r.fit.threshold, 3), s.size() ? number(s(0)) : QStringLiteral("-"),
                                 s.size() ? number(s(s.size() - 1)) : QStringLiteral("-"), number(r.fit.residual))
                            .arg(warningCell(run, entries));
    }
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      const CaseResult& r = run.results[i];
      if (listedCases(run) && !hasSeries(r)) continue;
      if (r.status == CaseStatus::identified) {  // koopinv identify: K from measured files, nothing tracked
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td colspan=\"%4\">identified from measurements; nothing tracked</td>%5</tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)))
                       .arg(claims ? 8 : 6)
                       .arg(warningCell(run, {i}));
        continue;
      }
      const auto [claim, verdict] = claimOf(run, i);
      const QString claimCells = claims ? QStringLiteral("<td>%1</td><td>%2</td>").arg(claim, verdict) : QString();
      if (r.tracking.metrics) {
        const TrackingMetrics& m = *r.tracking.metrics;
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td><td>%9</td>%10%11</tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)), number(m.maxAbsError), number(m.rmsError),
                            number(m.cleanMaxAbsError), number(m.sampleMaxAbsError), number(m.maxAbsU), number(m.maxAbsDuDt),
                            claimCells)
                       .arg(warningCell(run, {i}));
      } else {
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td colspan=\"6\">diverged at t = %4 s</td>%5%6</tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)), number(r.tracking.divergedAt), claimCells,
                            warningCell(run, {i}));
      }
    }
  }
  QString html;
  if (!identification.isEmpty())
    html += QStringLiteral("<h2>Identification</h2><table border=\"1\" cellpadding=\"2\" style=\"%1\">"
                           "<tr><th>run</th><th>study</th><th>seed</th><th>case</th><th>experiments</th><th>rank</th>"
                           "<th>threshold</th><th>s1</th><th>smallest s</th><th>residual</th>%2</tr>")
                .arg(QLatin1String(kTableStyle), warnings.shown() ? QStringLiteral("<th>warnings</th>") : QString()) +
            identification + QStringLiteral("</table>");
  if (!metrics.isEmpty())
    html += QStringLiteral("<h2>Tracking metrics</h2><p>The errors on the simulation grid inside each case's evaluation window; "
                           "y is the measured output (with the output noise h), C x the noise-free output. The input's "
                           "max |u| and max |du/dt| (the largest |u<sub>k+1</sub> - u<sub>k</sub>| / step) over the whole "
                           "horizon, the preview before y_d moves included.</p>"
                           "<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>run</th><th>case</th><th>max |y - y_d|</th>"
                           "<th>rms</th><th>max |C x - y_d|</th><th>at sample times</th><th>max |u|</th><th>max |du/dt|</th>%2%3</tr>")
                .arg(QLatin1String(kTableStyle),
                     claims ? QStringLiteral("<th>%1</th><th>here</th>").arg(esc(heading)) : QString(),
                     warnings.shown() ? QStringLiteral("<th>warnings</th>") : QString()) +
            metrics + QStringLiteral("</table>");
  html += warnings.list(report);
  for (const QString& note : omitted) html += QStringLiteral("<p><i>%1.</i></p>").arg(esc(note));
  QStringList notes;  // each study's note once, in the report's order
  for (const ReportRun& run : report.runs)
    if (!run.presentation.note.isEmpty() && !notes.contains(run.presentation.note)) notes << run.presentation.note;
  for (const QString& note : notes) html += QStringLiteral("<p>%1</p>").arg(esc(note));
  html += seedSummary(report);
  studies.clear();
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second || listingOf(report, run.study) != Listing::perLevel) continue;
    if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report, run.study)))
      html += repetitionTablesSection(*sweep);
  }
  return html;
}

}  // namespace koopinv::reports::pages
