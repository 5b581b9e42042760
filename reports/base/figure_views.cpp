// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/base/figure_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <QRegularExpression>

namespace koopinv::reports {

QString shortNumber(double value) {
  if (!std::isfinite(value)) return QStringLiteral("n/a");
  if (value == 0.0) return QStringLiteral("0");
  int exponent = static_cast<int>(std::floor(std::log10(std::abs(value))));
  double mantissa = std::round(value / std::pow(10.0, exponent) * 10.0) / 10.0;
  if (std::abs(mantissa) >= 10.0) {
    mantissa /= 10.0;
    ++exponent;
  }
  if (exponent >= -2 && exponent <= 2) return QString::number(mantissa * std::pow(10.0, exponent), 'g', 2);
  return QStringLiteral("%1e%2").arg(mantissa, 0, 'f', 1).arg(exponent);
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

QString runCaption(const CaseView& view) {
  return QStringLiteral("%1, run %2 (seed %3)").arg(view.study).arg(view.runId).arg(view.seed);
}

std::optional<SweepView> sweepOf(const std::vector<CaseView>& cases) {
  std::set<int> Ns;
  std::set<double> dts;
  for (const CaseView& c : cases) {
    Ns.insert(c.N);
    dts.insert(c.dt);
  }
  if (Ns.size() < 2 || dts.size() < 2) return std::nullopt;
  SweepView view;
  view.first = cases.front();
  view.N.assign(Ns.begin(), Ns.end());
  view.dt.assign(dts.begin(), dts.end());
  view.metric = QStringLiteral("max |y - y_d|");
  view.error = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(view.dt.size()), static_cast<Eigen::Index>(view.N.size()),
                                         std::numeric_limits<double>::quiet_NaN());
  for (const CaseView& c : cases) {
    if (!c.result->tracking.metrics) continue;
    const auto col = std::find(view.N.begin(), view.N.end(), c.N) - view.N.begin();
    const auto row = std::find(view.dt.begin(), view.dt.end(), c.dt) - view.dt.begin();
    view.error(row, col) = c.result->tracking.metrics->maxAbsError;
  }
  return view;
}

std::vector<ReferenceView> referenceViewsOf(const std::vector<CaseView>& entries) {
  std::vector<ReferenceView> views;
  std::vector<std::string> cases;  // in the run's order: their colours
  for (const CaseView& e : entries) {
    const CaseResult& r = *e.result;
    const std::string& caseLabel = r.caseLabel.empty() ? r.label : r.caseLabel;
    const auto known = std::find(cases.begin(), cases.end(), caseLabel);
    const int colour = static_cast<int>(known - cases.begin());
    if (known == cases.end()) cases.push_back(caseLabel);
    if (r.reference.empty() || r.tracking.t.size() == 0) continue;
    const QString reference = QString::fromStdString(r.reference);
    auto view = std::find_if(views.begin(), views.end(), [&](const ReferenceView& v) { return v.reference == reference; });
    if (view == views.end()) view = views.insert(views.end(), ReferenceView{reference, {}, {}});
    CaseView entry = e;
    entry.label = QString::fromStdString(caseLabel);
    view->entries.push_back(entry);
    view->colours.push_back(colour);
  }
  return views;
}

std::optional<RepetitionSweepView> repetitionSweepOf(const std::vector<CaseView>& cases) {
  // As a sweep over identification.repetitions labels its points, or as written ("5% M=10").
  static const QRegularExpression pattern(QStringLiteral("^(.*\\S)\\s+(?:M|repetitions)\\s*=\\s*(\\d+)$"));
  if (cases.empty()) return std::nullopt;
  RepetitionSweepView view;
  view.first = cases.front();
  view.metric = QStringLiteral("RMS of C x - y_d on the window (clean_rms_error)");
  std::vector<std::map<int, std::vector<double>>> byLevel;
  std::vector<std::map<int, std::vector<CaseView>>> entriesByLevel;
  std::set<std::int64_t> runs;
  for (const CaseView& c : cases) {
    const QRegularExpressionMatch match = pattern.match(c.label);
    if (!match.hasMatch() || match.captured(2).toInt() != c.repetitions) return std::nullopt;
    auto level = std::find_if(view.levels.begin(), view.levels.end(), [&](const RepetitionLevel& l) { return l.label == match.captured(1); });
    if (level == view.levels.end()) {
      level = view.levels.insert(view.levels.end(), RepetitionLevel{match.captured(1), {}, {}, {}, {}, {}, 0, {}});
      byLevel.emplace_back();
      entriesByLevel.emplace_back();
    }
    const auto k = static_cast<std::size_t>(level - view.levels.begin());
    std::vector<double>& values = byLevel[k][c.repetitions];
    entriesByLevel[k][c.repetitions].push_back(c);
    runs.insert(c.runId);
    if (c.result->tracking.metrics) {
      values.push_back(c.result->tracking.metrics->cleanRmsError);
    } else {
      ++level->diverged;
    }
  }
  bool swept = false;
  for (std::size_t k = 0; k < view.levels.size(); ++k) {
    RepetitionLevel& level = view.levels[k];
    for (const auto& [M, values] : byLevel[k]) {
      level.M.push_back(M);
      level.error.push_back(values);
      level.entries.push_back(entriesByLevel[k][M]);
      const auto q = [&values](double p) { return values.empty() ? std::numeric_limits<double>::quiet_NaN() : quantile(values, p); };
      level.median.push_back(q(0.5));
      level.lower.push_back(q(0.25));
      level.upper.push_back(q(0.75));
    }
    swept = swept || level.M.size() > 1;
  }
  if (!swept) return std::nullopt;
  view.runs = static_cast<int>(runs.size());
  return view;
}

double repetitionSlope(const RepetitionLevel& level) {
  std::vector<double> x, y;
  for (std::size_t j = 0; j < level.M.size(); ++j) {
    if (!(level.median[j] > 0.0)) continue;
    x.push_back(std::log(static_cast<double>(level.M[j])));
    y.push_back(std::log(level.median[j]));
  }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    mx += x[j] / n;
    my += y[j] / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    sxy += (x[j] - mx) * (y[j] - my);
    sxx += (x[j] - mx) * (x[j] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

CaseView caseView(const ReportRun& run, std::size_t i) {
  const CaseSpec& spec = run.specs[i];
  return {run.study, run.id, run.seed, QString::fromStdString(run.results[i].label), &run.results[i],
          spec.tracking.windowBegin, spec.tracking.windowEnd, spec.op.N, spec.op.dt,
          spec.identification.repetitions};
}

double maxAbsDesired(const CaseResult& r) { return r.tracking.yd.size() ? r.tracking.yd.cwiseAbs().maxCoeff() : 1.0; }

std::optional<double> referenceStart(const Tracking& tracking) {
  const Eigen::Index n = std::min(tracking.yd.size(), tracking.t.size());
  for (Eigen::Index k = 1; k < n; ++k) {
    if (tracking.yd(k) == tracking.yd(0)) continue;
    if (k == 1) return std::nullopt;  // moves from the start
    return tracking.t(k - 1);
  }
  return std::nullopt;
}

bool isMonteCarlo(const ReportRun& run) {
  std::set<int> repetitions;
  for (const CaseSpec& spec : run.specs) repetitions.insert(spec.identification.repetitions);
  return run.specs.size() > 1 && repetitions.size() == run.specs.size();
}

bool hasSeries(const CaseResult& r) { return r.tracking.t.size() > 0; }

bool listedCases(const ReportRun& run) { return run.results.size() > kMostListedCases; }

bool hasTestReferences(const ReportRun& run) {
  return std::any_of(run.results.begin(), run.results.end(), [](const CaseResult& r) { return !r.reference.empty(); });
}

std::vector<std::size_t> identifiedEntries(const ReportRun& run) {
  const bool perCase = hasTestReferences(run);
  std::vector<std::size_t> entries;
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    if (listedCases(run) && !hasSeries(run.results[i])) continue;
    if (run.results[i].fit.K.size() == 0) continue;  // a model-based baseline
    if (perCase && i > 0 && run.results[i].caseLabel == run.results[i - 1].caseLabel) continue;
    entries.push_back(i);
  }
  return entries;
}

std::vector<std::size_t> drawnIdentifications(const ReportRun& run) {
  const std::vector<std::size_t> all = identifiedEntries(run);
  if (all.size() <= kMostIdentificationFigures) return all;
  std::vector<std::size_t> drawn;
  for (std::size_t k = 0; k < kRepresentativeCases; ++k)
    drawn.push_back(all[(k * (all.size() - 1) + (kRepresentativeCases - 1) / 2) / (kRepresentativeCases - 1)]);
  return drawn;
}

QString identifiedLabel(const ReportRun& run, std::size_t i) {
  return QString::fromStdString(hasTestReferences(run) ? run.results[i].caseLabel : run.results[i].label);
}

std::vector<CaseView> runCases(const ReportRun& run) {
  std::vector<CaseView> views;
  for (std::size_t i = 0; i < run.results.size(); ++i) views.push_back(caseView(run, i));
  return views;
}

std::vector<CaseView> studyCases(const Report& report, const QString& study) {
  std::vector<CaseView> views;
  for (const ReportRun& run : report.runs) {
    if (run.study != study) continue;
    const std::vector<CaseView> entries = runCases(run);
    views.insert(views.end(), entries.begin(), entries.end());
  }
  return views;
}

std::vector<const ReportRun*> studyRuns(const Report& report, const QString& study) {
  std::vector<const ReportRun*> runs;
  for (const ReportRun& run : report.runs)
    if (run.study == study) runs.push_back(&run);
  return runs;
}

std::vector<CaseEntries> casesOf(const ReportRun& run) {
  std::vector<CaseEntries> cases;
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    const CaseResult& r = run.results[i];
    const QString label = QString::fromStdString(r.caseLabel.empty() ? r.label : r.caseLabel);
    if (cases.empty() || cases.back().label != label) cases.push_back({label, {}});
    cases.back().entries.push_back(i);
  }
  return cases;
}

QStringList referencesOf(const ReportRun& run) {
  QStringList references;
  for (const CaseResult& r : run.results)
    if (!r.reference.empty() && !references.contains(QString::fromStdString(r.reference))) references << QString::fromStdString(r.reference);
  return references;
}

}  // namespace koopinv::reports
