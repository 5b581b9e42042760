// SPDX-License-Identifier: GPL-3.0-or-later
// The pages of the studies beyond the paper's: the methods compared on the test references, the
// two designs compared, Theorem 2 over noise levels.

#include "reports/pages/pages.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include "reports/pages/html.h"

namespace koopinv::reports::pages {
namespace {

/// An entry's headline error: max |C x - y_d| on its window (clean_max_abs_error); with a
/// disturbed tracking also the measured max |y - y_d|. "diverged at t = 14.0" without metrics.
QString entryError(const ReportRun& run, std::size_t i) {
  const Tracking& t = run.results[i].tracking;
  if (!t.metrics) return QStringLiteral("diverged at t = %1").arg(t.divergedAt, 0, 'f', 1);
  const QString clean = shortNumber(t.metrics->cleanMaxAbsError);
  return run.specs[i].tracking.disturbance.active() ? QStringLiteral("%1 (y: %2)").arg(clean, shortNumber(t.metrics->maxAbsError)) : clean;
}

/// The entry of `c` on the test reference `reference`, or nothing.
std::optional<std::size_t> entryOn(const ReportRun& run, const CaseEntries& c, const QString& reference) {
  for (std::size_t i : c.entries)
    if (QString::fromStdString(run.results[i].reference) == reference) return i;
  return std::nullopt;
}

/// The first case of a run with the given method, or nothing.
const CaseEntries* caseWithMethod(const ReportRun& run, const std::vector<CaseEntries>& cases, Method method) {
  for (const CaseEntries& c : cases)
    if (run.results[c.entries.front()].method == method) return &c;
  return nullptr;
}

/// "1.2e-5 (GCV)", or "-" without regularisation.
QString lambdaText(const ReportRun& run, std::size_t i) {
  const OperatorFit& fit = run.results[i].fit;
  if (!(fit.lambda > 0.0)) return QStringLiteral("-");
  const LambdaChoice choice = run.specs[i].identification.regularisation.choice;
  return QStringLiteral("%1 (%2)").arg(shortNumber(fit.lambda), choice == LambdaChoice::gcv       ? QStringLiteral("GCV")
                                                                 : choice == LambdaChoice::holdout ? QStringLiteral("hold-out")
                                                                                                   : QStringLiteral("fixed"));
}

/// The stable inverse's max |C x - y_d| on the reference of entry f, for the cells beside the
/// other cases' errors.
QString floorText(const ReportRun& run, std::size_t f) {
  const auto& m = run.results[f].tracking.metrics;
  return m ? shortNumber(m->cleanMaxAbsError) : entryError(run, f);
}

/// Whether entry i tracks better than the floor entry f (both with metrics).
bool belowFloor(const ReportRun& run, std::size_t i, std::size_t f) {
  const auto &m = run.results[i].tracking.metrics, &floor = run.results[f].tracking.metrics;
  return m && floor && m->cleanMaxAbsError < floor->cleanMaxAbsError;
}

/// One row of the methods table: the case's method and identification, and per test reference
/// its error beside the floor's. Adds to `below` the case with the references on which it beats
/// the floor.
QString methodsRow(const ReportRun& run, const CaseEntries& c, const CaseEntries* floor, const QStringList& references, QStringList& below) {
  const std::size_t first = c.entries.front();
  const CaseResult& r = run.results[first];
  const bool koopman = r.method == Method::koopman;
  QStringList beaten;  // the references on which the case beats the floor
  QString html = QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td style=\"white-space: nowrap\">%6</td>")
                     .arg(esc(c.label), QString::fromLatin1(methodName(r.method)), koopman ? QString::fromLatin1(designName(r.design)) : QStringLiteral("-"),
                          koopman ? QString::number(r.experiments) : QStringLiteral("none (model)"), lambdaText(run, first),
                          koopman ? QStringLiteral("%1 of %2").arg(r.fit.rank).arg(r.fit.singularValues.size()) : QStringLiteral("-"));
  for (const QString& reference : references) {
    const std::optional<std::size_t> i = entryOn(run, c, reference);
    if (!i) {
      html += QStringLiteral("<td>-</td>");
      continue;
    }
    QString cell = entryError(run, *i);
    if (floor && floor != &c && run.results[*i].tracking.metrics) {
      if (const std::optional<std::size_t> f = entryOn(run, *floor, reference)) {
        cell += QStringLiteral(" (floor %1)").arg(floorText(run, *f));
        if (belowFloor(run, *i, *f)) beaten << esc(reference);
      }
    }
    html += QStringLiteral("<td>%1</td>").arg(cell);
  }
  if (!beaten.isEmpty()) below << QStringLiteral("%1 (%2)").arg(esc(c.label), beaten.join(QStringLiteral(", ")));
  return html + QStringLiteral("</tr>");
}

}  // namespace

/// A run with test references: one row per case with its method, identification and per test
/// reference the headline error beside the stable inverse's on the same reference.
QString methodsSection(const ReportRun& run) {
  const std::vector<CaseEntries> cases = casesOf(run);
  const QStringList references = referencesOf(run);
  const CaseEntries* floor = caseWithMethod(run, cases, Method::stable_inverse);
  const bool disturbed = std::any_of(run.specs.begin(), run.specs.end(), [](const CaseSpec& c) { return c.tracking.disturbance.active(); });
  QString html = QStringLiteral("<h2 style=\"page-break-before: always\">Methods compared: %1, run %2 (seed %3)</h2>"
                                "<p>Per test reference the largest noise-free tracking error max |C x - y_d| on the reference's "
                                "window (clean_max_abs_error)%4. ")
                     .arg(esc(run.study))
                     .arg(run.id)
                     .arg(run.seed)
                     .arg(disturbed ? QStringLiteral("; where the tracking is disturbed, the measured max |y - y_d| beside it")
                                    : QStringLiteral(": the tracking is noise-free, so it equals max |y - y_d|"));
  if (floor)
    html += QStringLiteral("In brackets the floor: the same error of the model-based stable inverse (case %1, which reads A, B, C) "
                           "on the same reference. ").arg(esc(floor->label));
  html += QStringLiteral("Experiments: the plant experiments the identification took (M repetitions included); lambda: the ridge "
                         "parameter relative to s1^2 and the rule that chose it.</p>"
                         "<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>case</th><th>method</th><th>design</th>"
                         "<th style=\"white-space: nowrap\">experiments</th><th>lambda</th><th>rank</th>")
              .arg(QLatin1String(kTableStyle));
  for (const QString& reference : references) {
    const std::optional<std::size_t> q = entryOn(run, cases.front(), reference);
    html += QStringLiteral("<th>%1<br>[%2, %3] s</th>").arg(esc(reference)).arg(q ? run.specs[*q].tracking.windowBegin : 0.0).arg(q ? run.specs[*q].tracking.windowEnd : 0.0);
  }
  html += QStringLiteral("</tr>");
  QStringList below;
  for (const CaseEntries& c : cases) html += methodsRow(run, c, floor, references, below);
  html += QStringLiteral("</table>");
  if (!below.isEmpty())
    html += QStringLiteral("<p>Below the floor, better than the stable inverse: %1.</p>").arg(below.join(QStringLiteral("; ")));
  return html;
}

namespace {

bool sameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

bool sameReference(const Reference& a, const Reference& b) {
  if (a.kind != b.kind || a.components.size() != b.components.size()) return false;
  for (std::size_t k = 0; k < a.components.size(); ++k) {
    const SineComponent &x = a.components[k], &y = b.components[k];
    if (x.amplitude != y.amplitude || x.frequency != y.frequency || x.phase != y.phase) return false;
  }
  return a.bandMin == b.bandMin && a.bandMax == b.bandMax && a.tones == b.tones && a.amplitude == b.amplitude &&
         a.from == b.from && a.to == b.to && a.start == b.start && a.end == b.end && a.smoothness == b.smoothness;
}

/// Whether two cases identify from the same training: plant, operator, grid, training reference,
/// samples, repetitions, disturbance, rank threshold and regularisation (not the design).
bool sameTraining(const CaseSpec& a, const CaseSpec& b) {
  const IdentificationSpec &x = a.identification, &y = b.identification;
  const RegularisationSpec &p = x.regularisation, &q = y.regularisation;
  return sameMatrix(a.plant.A, b.plant.A) && sameMatrix(a.plant.B, b.plant.B) && sameMatrix(a.plant.C, b.plant.C) &&
         sameMatrix(a.plant.G, b.plant.G) && sameMatrix(a.plant.x0, b.plant.x0) && a.relativeDegree == b.relativeDegree &&
         a.op.N == b.op.N && a.op.dt == b.op.dt && a.simulation.step == b.simulation.step &&
         a.simulation.identifyWith == b.simulation.identifyWith && sameReference(trainingReference(a), trainingReference(b)) &&
         x.samples.first == y.samples.first && x.samples.step == y.samples.step && x.samples.count == y.samples.count &&
         x.repetitions == y.repetitions && x.disturbance.w == y.disturbance.w && x.disturbance.h == y.disturbance.h &&
         x.disturbance.hold == y.disturbance.hold && x.rankThreshold == y.rankThreshold && p.ridge == q.ridge &&
         p.choice == q.choice && p.lambda == q.lambda && p.holdoutEvery == q.holdoutEvery;
}

/// The per-basis case with the same training as the shifted case `shifted`, or nothing.
const CaseEntries* perBasisTwin(const ReportRun& run, const std::vector<CaseEntries>& cases, const CaseEntries& shifted) {
  for (const CaseEntries& c : cases) {
    const std::size_t i = c.entries.front();
    if (run.results[i].method == Method::koopman && run.results[i].design == Design::per_basis &&
        sameTraining(run.specs[i], run.specs[shifted.entries.front()]))
      return &c;
  }
  return nullptr;
}

/// One shifted case against its per-basis twin.
struct DesignComparison {
  const CaseEntries* shifted = nullptr;
  const CaseEntries* perBasis = nullptr;  ///< null: no case with the same training
  double difference = 0.0;                ///< ||K_shifted - K_per-basis|| / ||K_per-basis||, from the stored K
  QStringList ratios;                     ///< per test reference, table cells
  QStringList worse, better;              ///< the references where the shifted error is larger (smaller) by 1%
};

DesignComparison designComparison(const ReportRun& run, const std::vector<CaseEntries>& cases, const CaseEntries& shifted) {
  DesignComparison c;
  c.shifted = &shifted;
  c.perBasis = perBasisTwin(run, cases, shifted);
  if (!c.perBasis) return c;
  const Eigen::VectorXd &Ks = run.results[shifted.entries.front()].fit.K, &Kp = run.results[c.perBasis->entries.front()].fit.K;
  c.difference = Ks.size() == Kp.size() && Kp.norm() > 0.0 ? (Ks - Kp).norm() / Kp.norm() : std::nan("");
  for (const QString& reference : referencesOf(run)) {
    const std::optional<std::size_t> a = entryOn(run, shifted, reference), b = entryOn(run, *c.perBasis, reference);
    const auto* ma = a && run.results[*a].tracking.metrics ? &*run.results[*a].tracking.metrics : nullptr;
    const auto* mb = b && run.results[*b].tracking.metrics ? &*run.results[*b].tracking.metrics : nullptr;
    if (!ma || !mb) {
      c.ratios << (a && b ? QStringLiteral("%1 against %2").arg(entryError(run, *a), entryError(run, *b)) : QStringLiteral("-"));
      continue;
    }
    const double ratio = ma->cleanMaxAbsError / mb->cleanMaxAbsError;
    c.ratios << QStringLiteral("%1 (%2 / %3)").arg(QString::number(ratio, 'f', 2), shortNumber(ma->cleanMaxAbsError), shortNumber(mb->cleanMaxAbsError));
    if (ratio > 1.01) c.worse << QStringLiteral("%1 (x%2)").arg(esc(reference), QString::number(ratio, 'f', 2));
    if (ratio < 0.99) c.better << QStringLiteral("%1 (x%2)").arg(esc(reference), QString::number(ratio, 'f', 2));
  }
  return c;
}

/// What the comparison says, in words: the same operator, or under noise worse or not.
QString designVerdict(const ReportRun& run, const DesignComparison& c) {
  const QString pair = QStringLiteral("<b>%1</b> against <b>%2</b>").arg(esc(c.shifted->label), esc(c.perBasis->label));
  const CaseSpec& spec = run.specs[c.shifted->entries.front()];
  const int experiments = run.results[c.shifted->entries.front()].experiments;
  const int perBasis = run.results[c.perBasis->entries.front()].experiments;
  if (!spec.identification.disturbance.active())
    return QStringLiteral("<p>%1, noise-free data: the operators differ by %2 relative, the tracking errors by the ratios above; "
                          "the shifted design needs %3 experiments instead of %4.</p>")
        .arg(pair, shortNumber(c.difference))
        .arg(experiments)
        .arg(perBasis);
  const QString samples =
      QStringLiteral("its O comes from %1 experiments instead of %2: one long experiment read at 2N = %3 shifted times (%4), so its %3 "
                     "shift rows share one noise realisation, where the per-basis design has an independent experiment per row")
          .arg(experiments)
          .arg(perBasis)
          .arg(2 * spec.op.N)
          .arg(spec.identification.derivatives == DerivativeSource::finite_difference
                   ? QStringLiteral("the derivative rows by finite differences of it")
                   : QStringLiteral("and %1 more for the derivative rows").arg(spec.relativeDegree));
  if (!c.worse.isEmpty())
    return QStringLiteral("<p>%1: <b>under noise the shifted design is worse</b> on %2; %3. The operators differ by %4 relative.%5</p>")
        .arg(pair, c.worse.join(QStringLiteral(", ")), samples, shortNumber(c.difference),
             c.better.isEmpty() ? QString() : QStringLiteral(" It is better on %1 with this seed.").arg(c.better.join(QStringLiteral(", "))));
  return QStringLiteral("<p>%1: under noise the shifted design is not worse on any test reference with this seed (one noise "
                        "realisation), although %2. The operators differ by %3 relative.</p>")
      .arg(pair, samples, shortNumber(c.difference));
}

}  // namespace

/// Every shifted case of a run against its per-basis twin; empty without shifted cases.
QString designsSection(const ReportRun& run) {
  const std::vector<CaseEntries> cases = casesOf(run);
  std::vector<DesignComparison> comparisons;
  for (const CaseEntries& c : cases) {
    const CaseResult& r = run.results[c.entries.front()];
    if (r.method == Method::koopman && r.design == Design::shifted) comparisons.push_back(designComparison(run, cases, c));
  }
  if (comparisons.empty()) return QString();
  QString html = QStringLiteral("<h3>The two designs compared</h3><p>Each shifted-design case against the per-basis case with the same "
                                "training (plant, N, dt, training reference, samples, repetitions, disturbance, rank threshold and "
                                "regularisation). The difference of K is computed from the stored operators; per test reference the "
                                "ratio of max |C x - y_d|, shifted / per-basis (above 1: the shifted design is worse).</p>"
                                "<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>shifted</th><th>per-basis</th>"
                                "<th>experiments</th><th>||K_s - K_p|| / ||K_p||</th>")
                     .arg(QLatin1String(kTableStyle));
  for (const QString& reference : referencesOf(run)) html += QStringLiteral("<th>%1</th>").arg(esc(reference));
  html += QStringLiteral("</tr>");
  QString verdicts;
  for (const DesignComparison& c : comparisons) {
    if (!c.perBasis) {
      verdicts += QStringLiteral("<p><b>%1</b>: no per-basis case of this run has the same training.</p>").arg(esc(c.shifted->label));
      continue;
    }
    html += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3 against %4</td><td>%5</td><td>%6</td></tr>")
                .arg(esc(c.shifted->label), esc(c.perBasis->label))
                .arg(run.results[c.shifted->entries.front()].experiments)
                .arg(run.results[c.perBasis->entries.front()].experiments)
                .arg(shortNumber(c.difference), c.ratios.join(QStringLiteral("</td><td>")));
    verdicts += designVerdict(run, c);
  }
  return html + QStringLiteral("</table>") + verdicts;
}

/// Theorem 2 over noise levels: per level the error at the smallest and largest M, their
/// ratio and the fitted slope, against 1/sqrt(M).
QString repetitionSweepSection(const RepetitionSweepView& view) {
  int firstM = std::numeric_limits<int>::max(), lastM = 0;
  for (const RepetitionLevel& level : view.levels) {
    firstM = std::min(firstM, level.M.front());
    lastM = std::max(lastM, level.M.back());
  }
  QString html = QStringLiteral("<h2 style=\"page-break-before: always\">Theorem 2 over noise levels: %1</h2><p>The %2, median over the %3 runs (seeds) of the study in "
                                "this report, per noise level and M. Averaging O over M repetitions should scale the error like "
                                "1/sqrt(M): a slope of -0.5 of log error against log M, and a ratio of sqrt(%5 / %4) = %6 between "
                                "M = %4 and M = %5. The slope is the least-squares fit over every M.</p>"
                                "<table border=\"1\" cellpadding=\"2\" style=\"%7\"><tr><th>level</th><th>median at M = %4</th>"
                                "<th>median at M = %5</th><th>ratio (1/sqrt(M): %6)</th><th>fitted slope (1/sqrt(M): -0.5)</th>"
                                "<th>diverged</th></tr>")
                     .arg(esc(view.first.study), esc(view.metric))
                     .arg(view.runs)
                     .arg(firstM)
                     .arg(lastM)
                     .arg(number(std::sqrt(static_cast<double>(lastM) / firstM), 3), QLatin1String(kTableStyle));
  for (const RepetitionLevel& level : view.levels) {
    const auto at = [&](int M) {
      const auto j = std::find(level.M.begin(), level.M.end(), M);
      return j == level.M.end() ? std::nan("") : level.median[static_cast<std::size_t>(j - level.M.begin())];
    };
    html += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td></tr>")
                .arg(esc(level.label), shortNumber(at(firstM)), shortNumber(at(lastM)), number(at(firstM) / at(lastM), 3),
                     number(repetitionSlope(level), 2))
                .arg(level.diverged);
  }
  return html + QStringLiteral("</table>");
}

namespace {

/// "42", or "40 to 42" when the runs differ.
QString rangeText(const std::vector<double>& values) {
  if (values.empty()) return QStringLiteral("-");
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *lo == *hi ? number(*lo) : QStringLiteral("%1 to %2").arg(number(*lo), number(*hi));
}

/// The median of `values`, "-" when there are none.
QString medianText(const std::vector<double>& values) {
  return values.empty() ? QStringLiteral("-") : number(quantile(values, 0.5));
}

/// One row of a level's table: the entries of every run at one M.
QString repetitionRow(int M, const std::vector<CaseView>& entries) {
  std::vector<double> experiments, rank, first, smallest, residual, measured, clean, rms;
  int diverged = 0;
  for (const CaseView& e : entries) {
    const CaseResult& r = *e.result;
    const Eigen::VectorXd& s = r.fit.singularValues;
    experiments.push_back(r.experiments);
    rank.push_back(r.fit.rank);
    if (s.size()) {
      first.push_back(s(0));
      smallest.push_back(s(s.size() - 1));
    }
    residual.push_back(r.fit.residual);
    if (!r.tracking.metrics) {
      ++diverged;
      continue;
    }
    measured.push_back(r.tracking.metrics->maxAbsError);
    clean.push_back(r.tracking.metrics->cleanMaxAbsError);
    rms.push_back(r.tracking.metrics->cleanRmsError);
  }
  return QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td><td>%9</td>"
                        "<td>%10</td></tr>")
      .arg(M)
      .arg(rangeText(experiments), rangeText(rank), medianText(first), medianText(smallest), medianText(residual),
           medianText(measured), medianText(clean), medianText(rms))
      .arg(diverged ? QStringLiteral("%1 (%2 diverged)").arg(entries.size()).arg(diverged) : QString::number(entries.size()));
}

}  // namespace

/// A sweep over M over several runs, in place of a row per entry: per noise level and M the
/// median over the runs.
QString repetitionTablesSection(const RepetitionSweepView& view) {
  std::set<std::int64_t> ids;
  std::size_t entries = 0;
  for (const RepetitionLevel& level : view.levels)
    for (const std::vector<CaseView>& atM : level.entries) {
      entries += atM.size();
      for (const CaseView& e : atM) ids.insert(e.runId);
    }
  QStringList runs;
  for (const std::int64_t id : ids) runs << QString::number(id);
  QString html = QStringLiteral("<h2>Identification and tracking per noise level: %1</h2><p>In place of a row per entry (%2 "
                                "entries of the runs %3): per noise level and M, the median over the %4 runs (seeds) of the "
                                "identification (s1 and the smallest singular value of O, the residual; experiments and rank "
                                "from smallest to largest) and of the tracking errors on the window, leaving out runs that "
                                "diverged. Every entry is in the database (koopinv runs show ID).</p>")
                     .arg(esc(view.first.study))
                     .arg(entries)
                     .arg(runs.join(QStringLiteral(", ")))
                     .arg(view.runs);
  for (const RepetitionLevel& level : view.levels) {
    // The level heads its table, so that a page break cannot part them.
    html += QStringLiteral("<p></p><table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th colspan=\"10\" align=\"left\">"
                           "noise level %2</th></tr><tr><th>M</th><th>experiments</th><th>rank</th><th>s1</th><th>smallest s</th>"
                           "<th>residual</th><th>max |y - y_d|</th><th>max |C x - y_d|</th><th>rms of C x - y_d</th><th>runs</th></tr>")
                .arg(QLatin1String(kTableStyle), esc(level.label));
    for (std::size_t j = 0; j < level.M.size(); ++j) html += repetitionRow(level.M[j], level.entries[j]);
    html += QStringLiteral("</table>");
  }
  return html;
}

}  // namespace koopinv::reports::pages
