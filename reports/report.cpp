// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/report.h"

#include <cmath>
#include <cstring>
#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <tuple>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include <QBuffer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QDir>
#include <QPdfWriter>
#include <QTextDocument>

#include <qcustomplot.h>

#include "common/files.h"
#include "core/number_text.h"
#include "reports/figure_export.h"
#include "reports/figures.h"
#include "reports/report_pages_beyond.h"
#include "reports/sidecar.h"
#include "reports/style.h"
#include "reports/surface/surface_renderer.h"

namespace koopinv::reports {
namespace pages {

QString esc(const QString& text) { return text.toHtmlEscaped(); }

QString number(double value, int digits) {
  return std::isfinite(value) ? QString::number(value, 'g', digits) : QStringLiteral("n/a");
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

}  // namespace pages

namespace {

using namespace pages;

/// One figure: a plot (draw), or a raster image (image, such as the OSMesa surface), with the
/// runs and data it shows.
struct FigureJob {
  QString stem;
  QString caption;
  std::function<void(QCustomPlot&)> draw;
  std::function<QImage(QSize)> image = {};
  std::vector<const ReportRun*> runs = {};
  std::vector<PlottedSeries> data = {};
};

/// The plotted series of a case's tracking (t, y, C x, y_d) or error figure.
std::vector<PlottedSeries> trackingData(const CaseResult& r, bool errors) {
  const Tracking& t = r.tracking;
  const QString label = QString::fromStdString(r.label);
  if (errors)
    return {{label + QStringLiteral(": t"), t.t}, {label + QStringLiteral(": y - y_d"), t.y - t.yd},
            {label + QStringLiteral(": C x - y_d"), t.yClean - t.yd}};
  return {{label + QStringLiteral(": t"), t.t}, {label + QStringLiteral(": y"), t.y},
          {label + QStringLiteral(": C x"), t.yClean}, {label + QStringLiteral(": y_d"), t.yd}};
}

CaseView caseView(const ReportRun& run, std::size_t i) {
  const CaseSpec& spec = run.specs[i];
  return {run.study, run.id, run.seed, QString::fromStdString(run.results[i].label), &run.results[i],
          spec.tracking.windowBegin, spec.tracking.windowEnd, spec.op.N, spec.op.dt,
          spec.identification.repetitions};
}

double maxAbsDesired(const CaseResult& r) { return r.tracking.yd.size() ? r.tracking.yd.cwiseAbs().maxCoeff() : 1.0; }

/// A study whose cases differ in the number of Monte Carlo repetitions M.
bool isMonteCarlo(const ReportRun& run) {
  std::set<int> repetitions;
  for (const CaseSpec& spec : run.specs) repetitions.insert(spec.identification.repetitions);
  return run.specs.size() > 1 && repetitions.size() == run.specs.size();
}

bool hasSeries(const CaseResult& r) { return r.tracking.t.size() > 0; }

/// Runs with this many cases (sweeps) list only the cases whose series were kept.
constexpr std::size_t kMostListedCases = 40;
bool listedCases(const ReportRun& run) { return run.results.size() > kMostListedCases; }

/// A run whose entries carry test references (tracking.references): its figures and tables go
/// per reference and per case rather than per entry.
bool hasTestReferences(const ReportRun& run) {
  return std::any_of(run.results.begin(), run.results.end(), [](const CaseResult& r) { return !r.reference.empty(); });
}

/// A run with more identified cases than this draws the identification of kRepresentativeCases.
constexpr std::size_t kMostIdentificationFigures = 8;
constexpr std::size_t kRepresentativeCases = 4;

/// The entries of a run with an identification to draw: every listed case with a K, once per
/// case for a run with test references (K is the same in every entry of a case).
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

/// The identified entries whose identification is drawn: all of them, or when there are more
/// than kMostIdentificationFigures, kRepresentativeCases evenly spaced in the study's order (the
/// first, the last and between: for a sweep over noise levels and M, low noise at small M to
/// high noise at large M).
std::vector<std::size_t> drawnIdentifications(const ReportRun& run) {
  const std::vector<std::size_t> all = identifiedEntries(run);
  if (all.size() <= kMostIdentificationFigures) return all;
  std::vector<std::size_t> drawn;
  for (std::size_t k = 0; k < kRepresentativeCases; ++k)
    drawn.push_back(all[(k * (all.size() - 1) + (kRepresentativeCases - 1) / 2) / (kRepresentativeCases - 1)]);
  return drawn;
}

/// The label of entry i as its identification is named: the case's for a run with test references.
QString identifiedLabel(const ReportRun& run, std::size_t i) {
  return QString::fromStdString(hasTestReferences(run) ? run.results[i].caseLabel : run.results[i].label);
}

/// The series of one test reference's tracking figure (errors: of its error figure): t and y_d
/// of the longest entry, then each entry's C x (or |C x - y_d|); a diverged entry's series is
/// shorter, the first values of t.
std::vector<PlottedSeries> referenceData(const ReferenceView& view, bool errors) {
  const auto longest = std::max_element(view.entries.begin(), view.entries.end(), [](const CaseView& a, const CaseView& b) {
    return a.result->tracking.t.size() < b.result->tracking.t.size();
  });
  std::vector<PlottedSeries> data{{view.reference + QStringLiteral(": t"), longest->result->tracking.t}};
  if (!errors) data.push_back({view.reference + QStringLiteral(": y_d"), longest->result->tracking.yd});
  for (const CaseView& e : view.entries) {
    const Tracking& t = e.result->tracking;
    const QString label = QString::fromStdString(e.result->label);
    if (errors) {
      data.push_back({label + QStringLiteral(": |C x - y_d|"), (t.yClean - t.yd).cwiseAbs()});
    } else {
      data.push_back({label + QStringLiteral(": C x"), t.yClean});
    }
  }
  return data;
}

Eigen::RowVectorXd rowOf(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::RowVectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

/// The series of a ridge case's trade-off figure: its path and the chosen point.
std::vector<PlottedSeries> regularisationData(const CaseView& view) {
  const OperatorFit& fit = view.result->fit;
  const QString& label = view.label;
  return {{label + QStringLiteral(": lambda"), rowOf(fit.path.lambda)},
          {label + QStringLiteral(": criterion"), rowOf(fit.path.criterion)},
          {label + QStringLiteral(": residual"), rowOf(fit.path.residual)},
          {label + QStringLiteral(": ||K_lambda||"), rowOf(fit.path.norm)},
          {label + QStringLiteral(": chosen lambda, residual, ||K||"), Eigen::RowVector3d(fit.lambda, fit.residual, fit.K.norm())}};
}

/// The series of the repetition sweep figure: per level M, the median, the quartiles and every
/// run's value (M by M, runs in the report's order).
std::vector<PlottedSeries> repetitionData(const RepetitionSweepView& view) {
  std::vector<PlottedSeries> data;
  for (const RepetitionLevel& level : view.levels) {
    std::vector<double> M, every;
    for (std::size_t j = 0; j < level.M.size(); ++j) {
      M.push_back(level.M[j]);
      every.insert(every.end(), level.error[j].begin(), level.error[j].end());
    }
    data.push_back({level.label + QStringLiteral(": M"), rowOf(M)});
    data.push_back({level.label + QStringLiteral(": median clean_rms_error"), rowOf(level.median)});
    data.push_back({level.label + QStringLiteral(": lower quartile"), rowOf(level.lower)});
    data.push_back({level.label + QStringLiteral(": upper quartile"), rowOf(level.upper)});
    data.push_back({level.label + QStringLiteral(": every run"), rowOf(every)});
  }
  return data;
}

/// Every entry of a run, as the figures see them.
std::vector<CaseView> runCases(const ReportRun& run) {
  std::vector<CaseView> views;
  for (std::size_t i = 0; i < run.results.size(); ++i) views.push_back(caseView(run, i));
  return views;
}

/// Every entry of every run of `study`, as the figures see them.
std::vector<CaseView> studyCases(const Report& report, const QString& study) {
  std::vector<CaseView> views;
  for (const ReportRun& run : report.runs) {
    if (run.study != study) continue;
    const std::vector<CaseView> entries = runCases(run);
    views.insert(views.end(), entries.begin(), entries.end());
  }
  return views;
}

/// The runs of `study` in the report.
std::vector<const ReportRun*> studyRuns(const Report& report, const QString& study) {
  std::vector<const ReportRun*> runs;
  for (const ReportRun& run : report.runs)
    if (run.study == study) runs.push_back(&run);
  return runs;
}

/// The grid of a sweep: N, dt and the error (row by row, dt slowest).
std::vector<PlottedSeries> sweepData(const SweepView& sweep) {
  Eigen::RowVectorXd N(static_cast<Eigen::Index>(sweep.N.size())), dt(static_cast<Eigen::Index>(sweep.dt.size()));
  for (std::size_t i = 0; i < sweep.N.size(); ++i) N(static_cast<Eigen::Index>(i)) = sweep.N[i];
  for (std::size_t i = 0; i < sweep.dt.size(); ++i) dt(static_cast<Eigen::Index>(i)) = sweep.dt[i];
  const Eigen::MatrixXd rowMajor = sweep.error.transpose();
  return {{QStringLiteral("N"), N}, {QStringLiteral("dt"), dt},
          {sweep.metric, Eigen::Map<const Eigen::RowVectorXd>(rowMajor.data(), rowMajor.size())}};
}

std::vector<FigureJob> figureJobs(const Report& report) {
  std::vector<FigureJob> jobs;
  int number = 0;
  const auto stem = [&](const QString& kind) { return QStringLiteral("fig%1-%2").arg(++number).arg(kind); };
  // The first run of each study is the one whose series are drawn; the others give spreads.
  std::vector<const ReportRun*> shown;
  std::set<QString> studies;
  for (const ReportRun& run : report.runs)
    if (studies.insert(run.study).second) shown.push_back(&run);
  std::set<const ReportRun*> done;

  const auto addTracking = [&](const ReportRun& run, const QString& paperFigure) {
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      if (!hasSeries(run.results[i])) continue;  // not kept (store_series)
      const CaseView view = caseView(run, i);
      const double bound = 0.05 * maxAbsDesired(run.results[i]);
      const QString prefix = paperFigure.isEmpty() ? QString() : paperFigure + QStringLiteral(": ");
      jobs.push_back({stem(QStringLiteral("tracking")),
                      prefix + QStringLiteral("y, its noise-free part C x and y_d (%1, case %2).").arg(runCaption(view), view.label),
                      [view](QCustomPlot& p) { trackingFigure(p, view); }, {}, {&run}, trackingData(run.results[i], false)});
      jobs.push_back({stem(QStringLiteral("error")),
                      QStringLiteral("%1the tracking error, measured and noise-free, with the bound 0.05 max |y_d| (%2, case %3).")
                          .arg(paperFigure.isEmpty() ? QString() : QStringLiteral("After the paper's Figure 2: "), runCaption(view), view.label),
                      [view, bound](QCustomPlot& p) { errorFigure(p, view, bound); }, {}, {&run}, trackingData(run.results[i], true)});
    }
    done.insert(&run);
  };
  const auto addReferences = [&](const ReportRun& run) {
    for (const ReferenceView& view : referenceViewsOf(runCases(run))) {
      const CaseView& any = view.entries.front();
      jobs.push_back({stem(QStringLiteral("reference-tracking")),
                      QStringLiteral("The test reference \"%1\": y_d and the noise-free output C x of every case (%2); the y axis "
                                     "is clipped around y_d, a diverged case is drawn up to its divergence.")
                          .arg(view.reference, runCaption(any)),
                      [view](QCustomPlot& p) { referenceTrackingFigure(p, view); }, {}, {&run}, referenceData(view, false)});
      jobs.push_back({stem(QStringLiteral("reference-error")),
                      QStringLiteral("The noise-free tracking error |C x - y_d| on \"%1\" (log scale), every case, the window "
                                     "[%2, %3] s shaded (%4).")
                          .arg(view.reference)
                          .arg(any.windowBegin)
                          .arg(any.windowEnd)
                          .arg(runCaption(any)),
                      [view](QCustomPlot& p) { referenceErrorFigure(p, view); }, {}, {&run}, referenceData(view, true)});
    }
    done.insert(&run);
  };
  const auto addRegularisation = [&](const ReportRun& run) {
    for (const CaseEntries& c : casesOf(run)) {
      const std::size_t i = c.entries.front();
      if (run.results[i].fit.path.lambda.empty()) continue;
      CaseView view = caseView(run, i);
      view.label = c.label;
      const LambdaChoice choice = run.specs[i].identification.regularisation.choice;
      const QString rule = choice == LambdaChoice::gcv       ? QStringLiteral("chosen by generalised cross-validation (GCV minimum)")
                           : choice == LambdaChoice::holdout ? QStringLiteral("chosen by hold-out (one sample in %1 held out; criterion "
                                                                              "the held-out RMS residual)")
                                                                   .arg(run.specs[i].identification.regularisation.holdoutEvery)
                                                             : QStringLiteral("fixed in the study (the criterion drawn is GCV)");
      jobs.push_back({stem(QStringLiteral("regularisation")),
                      QStringLiteral("Ridge regularisation of case %1 (%2): lambda = %3 relative to s1^2, %4. Left the criterion "
                                     "over the lambda grid, right the L-curve (residual against ||K_lambda||), the choice marked.")
                          .arg(c.label, runCaption(view), shortNumber(run.results[i].fit.lambda), rule),
                      [view, choice](QCustomPlot& p) { regularisationFigure(p, view, choice); }, {}, {&run}, regularisationData(view)});
    }
  };
  const auto addMonteCarlo = [&](const ReportRun& run, const QString& prefix) {
    MonteCarloView view;
    for (std::size_t i = 0; i < run.results.size(); ++i) view.curves.push_back(caseView(run, i));
    int runs = 0;
    for (const ReportRun& other : report.runs) {
      if (other.study != run.study) continue;
      ++runs;
      for (std::size_t i = 0; i < other.results.size(); ++i) view.spread.push_back(caseView(other, i));
    }
    if (runs < 2) view.spread.clear();
    std::vector<const ReportRun*> used{&run};
    std::vector<PlottedSeries> data;
    for (const CaseResult& r : run.results) {
      std::vector<PlottedSeries> errors = trackingData(r, true);
      data.push_back(errors[0]);
      data.push_back(errors[2]);
    }
    if (!view.spread.empty()) {
      Eigen::RowVectorXd spread(static_cast<Eigen::Index>(view.spread.size()));
      for (std::size_t k = 0; k < view.spread.size(); ++k) {
        const auto& m = view.spread[k].result->tracking.metrics;
        spread(static_cast<Eigen::Index>(k)) = m ? m->maxAbsError : std::numeric_limits<double>::quiet_NaN();
      }
      data.push_back({QStringLiteral("max |C x - y_d| of every case of every run"), spread});
      for (const ReportRun& other : report.runs)
        if (other.study == run.study && &other != &run) used.push_back(&other);
    }
    jobs.push_back({stem(QStringLiteral("monte-carlo")),
                    prefix + QStringLiteral("the noise-free tracking error with K from disturbed data averaged over M repetitions (%1)%2.")
                                 .arg(runCaption(view.curves.front()))
                                 .arg(runs > 1 ? QStringLiteral("; right, max |C x - y_d| over the %1 runs of the study").arg(runs) : QString()),
                    [view](QCustomPlot& p) { monteCarloFigure(p, view); }, {}, used, data});
    done.insert(&run);
  };

  // The paper's Figures 1-3 first.
  for (const ReportRun* run : shown)
    if (run->study == QStringLiteral("paper-disturbed")) addTracking(*run, QStringLiteral("After the paper's Figure 1"));
  for (const ReportRun* run : shown)
    if (run->study == QStringLiteral("paper-monte-carlo")) addMonteCarlo(*run, QStringLiteral("After the paper's Figure 3: "));
  for (const ReportRun* run : shown) {
    const std::vector<CaseView> views = runCases(*run);
    if (const std::optional<SweepView> sweep = sweepOf(views)) {
      jobs.push_back({stem(QStringLiteral("sweep")),
                      QStringLiteral("The error of every (N, dt) of the sweep (%1 points, %2), and against the preview N dt: "
                                     "it falls like e^(-N dt) (the right-half-plane zero at +1) down to a floor.")
                          .arg(views.size())
                          .arg(runCaption(views.front())),
                      [view = *sweep](QCustomPlot& p) { sweepFigure(p, view); }, {}, {run}, sweepData(*sweep)});
      SurfaceData surface;
      surface.x.assign(sweep->N.begin(), sweep->N.end());
      surface.y = sweep->dt;
      surface.z = sweep->error;
      surface.xLabel = QStringLiteral("N");
      surface.yLabel = QStringLiteral("dt (s)");
      surface.zLabel = sweep->metric;
      surface.title = QStringLiteral("Theorem 1 as a surface: %1").arg(runCaption(sweep->first));
      jobs.push_back({stem(QStringLiteral("surface")),
                      QStringLiteral("The same error as a lit surface over (N, dt), log scale (rendered with OSMesa)."), {},
                      [surface](QSize size) { return renderSurface(surface, size); }, {run}, sweepData(*sweep)});
    }
  }
  for (const ReportRun* run : shown) {
    if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report, run->study))) {
      jobs.push_back({stem(QStringLiteral("noise-sweep")),
                      QStringLiteral("Theorem 2 over noise levels (%1): the %2 against the repetitions M, log-log; per level the "
                                     "median over the %3 runs (seeds), the band between the quartiles, and dashed "
                                     "1/sqrt(M) through the median at the smallest M.")
                          .arg(run->study, sweep->metric)
                          .arg(sweep->runs),
                      [view = *sweep](QCustomPlot& p) { repetitionSweepFigure(p, view); }, {}, studyRuns(report, run->study),
                      repetitionData(*sweep)});
    }
  }
  for (const ReportRun* run : shown) {
    if (done.count(run)) continue;
    if (hasTestReferences(*run)) {
      addReferences(*run);
    } else if (isMonteCarlo(*run)) {
      addMonteCarlo(*run, QString());
    } else {
      addTracking(*run, QString());
    }
  }
  for (const ReportRun* run : shown) addRegularisation(*run);
  for (const ReportRun* run : shown) {
    const std::size_t identified = identifiedEntries(*run).size();
    const std::vector<std::size_t> drawn = drawnIdentifications(*run);
    for (const std::size_t i : drawn) {
      CaseView view = caseView(*run, i);
      view.label = identifiedLabel(*run, i);
      QString source;  // where O came from, when not from the study's simulated experiments
      if (run->measurement)
        source = QStringLiteral(", from %1 measured files").arg(run->measurement->files);
      QString sample;  // when the figures show a handful of the cases
      if (drawn.size() < identified)
        sample = QStringLiteral(" One of %1 representative cases of the %2 (see the note under the tables).").arg(drawn.size()).arg(identified);
      jobs.push_back({stem(QStringLiteral("identification")),
                      QStringLiteral("Identification of %1, case %2%3: singular values of O with the rank threshold, and the entries of K by shift.%4")
                          .arg(runCaption(view), view.label, source, sample),
                      [view](QCustomPlot& p) { diagnosticsFigure(p, view); }, {}, {run},
                      {{view.label + QStringLiteral(": singular values"), run->results[i].fit.singularValues.transpose()},
                       {view.label + QStringLiteral(": K"), run->results[i].fit.K.transpose()}}});
    }
  }
  return jobs;
}

/// The code version, saying when the build's tree had uncommitted changes (git describe marks
/// that with -dirty already; a build without git does not).
QString codeText(const ReportRun& run) {
  const bool marked = run.codeVersion.endsWith(QStringLiteral("-dirty"));
  return run.codeVersion + (run.codeDirty && !marked ? QStringLiteral(" (uncommitted changes)") : QString());
}

QString matrixText(const Eigen::MatrixXd& M) {
  QStringList rows;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    QStringList row;
    for (Eigen::Index j = 0; j < M.cols(); ++j) row << QStringLiteral("%1").arg(QString::number(M(i, j), 'g', 6), 9);
    rows << QStringLiteral("[") + row.join(QLatin1Char(' ')) + QStringLiteral(" ]");
  }
  return rows.join(QLatin1Char('\n'));
}

QString plantSection(const ReportRun& run) {
  const Plant& plant = run.specs.front().plant;
  const PlantProperties p = analysePlant(plant);
  QStringList zeros;
  for (const auto& z : p.zeros) {
    zeros << (z.real() > 0.0 ? QStringLiteral("<b style=\"color:#b03a2e\">%1 (right half plane)</b>").arg(esc(QString::fromStdString(complexText(z))))
                             : esc(QString::fromStdString(complexText(z))));
  }
  QStringList poles;
  for (const auto& z : p.poles) poles << esc(QString::fromStdString(complexText(z)));
  QString html = QStringLiteral("<h2>The plant of %1</h2>").arg(esc(run.study));
  html += QStringLiteral("<p>dx/dt = A x + B u + G w,&nbsp;&nbsp; y = C x + h,&nbsp;&nbsp; x(0) = x0 (Eq. 2); the method "
                         "sees only the relative degree r.</p>");
  if (run.measurement)
    html += QStringLiteral("<p>Run %1 was identified from measured files: this is the model of the study its plan was designed "
                           "from, not the plant that was measured.</p>")
                .arg(run.id);
  html += QStringLiteral("<table cellpadding=\"3\" style=\"%1\"><tr><td valign=\"top\"><pre>A =\n%2</pre></td>"
                         "<td valign=\"top\"><pre>B^T = %3\nC   = %4\nG^T = %5\nx0^T = %6</pre></td></tr></table>")
              .arg(QLatin1String(kTableStyle), esc(matrixText(plant.A)), esc(matrixText(plant.B.transpose())),
                   esc(matrixText(plant.C)), esc(matrixText(plant.G.transpose())), esc(matrixText(plant.x0.transpose())));
  html += QStringLiteral("<p>Poles: %1.<br>Zeros: %2.<br>Relative degree %3 (given: %4); high-frequency gain %5; DC gain %6.</p>")
              .arg(poles.join(QStringLiteral(", ")), zeros.isEmpty() ? QStringLiteral("none") : zeros.join(QStringLiteral(", ")))
              .arg(p.relativeDegree)
              .arg(run.specs.front().relativeDegree)
              .arg(number(p.highFrequencyGain, 6), number(p.dcGain, 6));
  return html;
}

QString settingsSection(const ReportRun& run) {
  QString html = QStringLiteral("<h3>Settings of %1</h3><table border=\"1\" cellpadding=\"2\" style=\"%2\">")
                     .arg(esc(run.study), QLatin1String(kTableStyle));
  for (const auto& [path, value] : run.settings) {
    if (path.startsWith(QStringLiteral("plant."))) continue;  // shown with the plant
    html += QStringLiteral("<tr><td><tt>%1</tt></td><td><tt>%2</tt></td></tr>").arg(esc(path), esc(value));
  }
  return html + QStringLiteral("</table>");
}

/// The paper's claim for a case, and whether the run meets it.
std::pair<QString, QString> paperClaim(const ReportRun& run, std::size_t i) {
  const CaseResult& r = run.results[i];
  if (!r.tracking.metrics) return {QStringLiteral("-"), QStringLiteral("diverged")};
  const TrackingMetrics& m = *r.tracking.metrics;
  if (run.study == QStringLiteral("paper-nominal"))
    return {QStringLiteral("max error at most 1e-8 (exact data)"), m.maxAbsError <= 1e-8 ? QStringLiteral("holds") : QStringLiteral("fails")};
  if (run.study == QStringLiteral("paper-disturbed")) {
    const double bound = 0.05 * maxAbsDesired(r);
    const auto verdict = [&](double value) { return value < bound ? QStringLiteral("yes") : QStringLiteral("no"); };
    return {QStringLiteral("error &lt; 0.05 max |y_d| (Section V.B)"),
            QStringLiteral("samples %1, noise-free %2, grid %3")
                .arg(verdict(m.sampleMaxAbsError), verdict(m.cleanMaxAbsError), verdict(m.maxAbsError))};
  }
  if (run.study == QStringLiteral("paper-monte-carlo") && i > 0 && run.results[i - 1].tracking.metrics) {
    const double before = run.results[i - 1].tracking.metrics->maxAbsError;
    return {QStringLiteral("error falls as M grows (Theorem 2)"),
            m.maxAbsError < before ? QStringLiteral("holds against the previous M") : QStringLiteral("not for this seed")};
  }
  if (run.study == QStringLiteral("paper-monte-carlo")) return {QStringLiteral("error falls as M grows (Theorem 2)"), QStringLiteral("-")};
  return {QStringLiteral("-"), QStringLiteral("-")};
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

QString resultsSection(const Report& report) {
  QString identification, metrics;  // the rows of the two tables
  QStringList omitted;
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
    const bool perCase = hasTestReferences(run);  // K is the same in every entry of a case
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      const CaseResult& r = run.results[i];
      if (listedCases(run) && !hasSeries(r)) continue;
      if (perCase && i > 0 && r.caseLabel == run.results[i - 1].caseLabel) continue;
      const QString label = QString::fromStdString(perCase ? r.caseLabel : r.label);
      if (r.method != Method::koopman) {
        identification += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td colspan=\"6\">%5: model-based, no identification</td></tr>")
                              .arg(run.id)
                              .arg(esc(run.study))
                              .arg(run.seed)
                              .arg(esc(label), QString::fromLatin1(methodName(r.method)));
        continue;
      }
      const Eigen::VectorXd& s = r.fit.singularValues;
      identification += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6 of %7</td><td>%8</td>"
                                       "<td>%9</td><td>%10</td><td>%11</td></tr>")
                            .arg(run.id)
                            .arg(esc(run.study))
                            .arg(run.seed)
                            .arg(esc(label))
                            .arg(r.experiments)
                            .arg(r.fit.rank)
                            .arg(s.size())
                            .arg(number(r.fit.threshold, 3), s.size() ? number(s(0)) : QStringLiteral("-"),
                                 s.size() ? number(s(s.size() - 1)) : QStringLiteral("-"), number(r.fit.residual));
    }
    for (std::size_t i = 0; i < run.results.size(); ++i) {
      const CaseResult& r = run.results[i];
      if (listedCases(run) && !hasSeries(r)) continue;
      if (r.status == CaseStatus::identified) {  // koopinv identify: K from measured files, nothing tracked
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td colspan=\"6\">identified from measurements; nothing tracked</td></tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)));
        continue;
      }
      const auto [claim, verdict] = paperClaim(run, i);
      if (r.tracking.metrics) {
        const TrackingMetrics& m = *r.tracking.metrics;
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td><td>%9</td></tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)), number(m.maxAbsError), number(m.rmsError),
                            number(m.cleanMaxAbsError), number(m.sampleMaxAbsError), claim, verdict);
      } else {
        metrics += QStringLiteral("<tr><td>%1</td><td>%2 / %3</td><td colspan=\"4\">diverged at t = %4 s</td><td>%5</td><td>%6</td></tr>")
                       .arg(run.id)
                       .arg(esc(run.study), esc(QString::fromStdString(r.label)), number(r.tracking.divergedAt), claim, verdict);
      }
    }
  }
  QString html;
  if (!identification.isEmpty())
    html += QStringLiteral("<h2>Identification</h2><table border=\"1\" cellpadding=\"2\" style=\"%1\">"
                           "<tr><th>run</th><th>study</th><th>seed</th><th>case</th><th>experiments</th><th>rank</th>"
                           "<th>threshold</th><th>s1</th><th>smallest s</th><th>residual</th></tr>")
                .arg(QLatin1String(kTableStyle)) +
            identification + QStringLiteral("</table>");
  if (!metrics.isEmpty())
    html += QStringLiteral("<h2>Tracking metrics</h2><p>On the simulation grid inside each case's evaluation window; "
                           "y is the measured output (with the output noise h), C x the noise-free output.</p>"
                           "<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>run</th><th>case</th><th>max |y - y_d|</th>"
                           "<th>rms</th><th>max |C x - y_d|</th><th>at sample times</th><th>the paper's claim</th><th>here</th></tr>")
                .arg(QLatin1String(kTableStyle)) +
            metrics + QStringLiteral("</table>");
  for (const QString& note : omitted) html += QStringLiteral("<p><i>%1.</i></p>").arg(esc(note));
  if (report.runs.front().study == QStringLiteral("paper-disturbed") ||
      std::any_of(report.runs.begin(), report.runs.end(), [](const ReportRun& r) { return r.study == QStringLiteral("paper-disturbed"); }))
    html += QStringLiteral("<p>For paper-disturbed, \"samples\", \"noise-free\" and \"grid\" say whether the error stays below "
                           "0.05 max |y_d| at the identification sample times, for C x, and for y on the whole grid: the measured "
                           "output carries the 5% output noise, which alone reaches 0.05 |y|.</p>");
  html += seedSummary(report);
  studies.clear();
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second || listingOf(report, run.study) != Listing::perLevel) continue;
    if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report, run.study)))
      html += repetitionTablesSection(*sweep);
  }
  return html;
}

QString titleSection(const Report& report) {
  QString html = QStringLiteral("<h1>koopinv report: %1</h1>").arg(esc(report.name));
  html += QStringLiteral("<p>Data-driven output tracking of a linear non-minimum-phase plant with the Koopman-type inverse "
                         "operator u(t) = &lt;K, &Phi;(t)&gt;, K identified from plant experiments as K<sup>T</sup> = O<sub>d</sub> "
                         "O<sup>+</sup> (Li and Ji, Eq. 29), with Monte Carlo averaging of O (Theorem 2).</p>");
  html += QStringLiteral("<table border=\"1\" cellpadding=\"3\" style=\"%1\"><tr><th>run id</th><th>study</th><th>seed</th>"
                         "<th>date (UTC)</th><th>code version</th><th>status</th></tr>")
              .arg(QLatin1String(kTableStyle));
  for (const ReportRun& run : report.runs) {
    html += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>ok</td></tr>")
                .arg(run.id)
                .arg(esc(run.study))
                .arg(run.seed)
                .arg(run.started.toUTC().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss")),
                     esc(codeText(run)));
  }
  html += QStringLiteral("</table><p>Every number and figure of this report is drawn from the runs stored in <tt>%1</tt>; "
                         "nothing is recomputed.</p>")
              .arg(esc(report.databasePath));
  for (const ReportRun& run : report.runs) {
    if (!run.measurement) continue;
    const Measurement& m = *run.measurement;
    html += QStringLiteral("<p><b>Run %1 was identified from %2 measured files</b> (koopinv identify: %3 experiments, M = %4 "
                           "repetitions each) in <tt>%5</tt>, made by the experiment plan in <tt>%6</tt>; y was read at the plan's "
                           "reading times %7. Nothing was tracked: the report shows K and its identification, no tracking.</p>")
                .arg(run.id)
                .arg(m.files)
                .arg(m.experiments)
                .arg(m.repetitions)
                .arg(esc(m.measured), esc(m.plan),
                     m.interpolated ? QStringLiteral("by linear interpolation between the recorded samples (--interpolate)")
                                    : QStringLiteral("exactly, on recorded samples"));
  }
  for (const ReportRun& run : report.runs)
    if (!run.description.isEmpty() && &run == &*std::find_if(report.runs.begin(), report.runs.end(), [&](const ReportRun& r) { return r.study == run.study; }))
      html += QStringLiteral("<p><b>%1</b>: %2</p>").arg(esc(run.study), esc(run.description));
  return html + QStringLiteral("<p style=\"page-break-after: always\"></p>");
}

QString reproducibilitySection(const Report& report) {
  QString html = QStringLiteral("<h2>Reproducibility</h2><p>The same study and seed give the same numbers, bit for bit, on any "
                                "thread count. To replay a run:</p><table border=\"1\" cellpadding=\"2\" style=\"%1\">"
                                "<tr><th>run</th><th>replay</th><th>made by</th></tr>")
                     .arg(QLatin1String(kTableStyle));
  for (const ReportRun& run : report.runs)
    html += QStringLiteral("<tr><td>%1</td><td><tt>%2</tt></td><td><tt>%3</tt></td></tr>").arg(run.id).arg(esc(run.replay), esc(run.command));
  html += QStringLiteral("</table>");
  if (std::any_of(report.runs.begin(), report.runs.end(), [](const ReportRun& r) { return r.measurement.has_value(); }))
    html += QStringLiteral("<p>A run identified from measurements is replayed from the same files: koopinv identify checks the "
                           "plan's files against the SHA-256 in its manifest, and the run stores the SHA-256 of every measured "
                           "file it read.</p>");
  html += QStringLiteral("<table border=\"1\" cellpadding=\"2\" style=\"%1\"><tr><th>run</th><th>code</th><th>Eigen</th>"
                         "<th>Qt</th><th>SQLite</th><th>compiler</th><th>host</th><th>wall / compute (s)</th><th>threads</th></tr>")
              .arg(QLatin1String(kTableStyle));
  for (const ReportRun& run : report.runs) {
    html += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8 / %9</td><td>%10</td></tr>")
                .arg(run.id)
                .arg(esc(codeText(run)), esc(run.eigenVersion),
                     esc(run.qtVersion), esc(run.sqliteVersion), esc(run.compiler), esc(run.host), number(run.wallSeconds, 3),
                     number(run.computeSeconds, 3))
                .arg(run.threads);
  }
  return html + QStringLiteral("</table>");
}

QString bodyHtml(const Report& report) {
  QString html = titleSection(report);
  std::set<QString> studies;
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second) continue;
    html += plantSection(run) + settingsSection(run);
  }
  // The summaries of the studies beyond the paper's before the tables of every entry.
  studies.clear();
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second) continue;
    if (hasTestReferences(run)) html += methodsSection(run) + designsSection(run);
    if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report, run.study)))
      html += repetitionSweepSection(*sweep);
  }
  return html + resultsSection(report);
}

/// The A4 page at 96 dpi, in pixels, and its margins.
constexpr double kPageWidth = 793.7, kPageHeight = 1122.5, kMargin = 56.0, kFooter = 28.0;

void footer(QPainter& painter, int page, int pages, const QString& name) {
  painter.save();
  painter.setFont(styleFont(8.0));
  painter.setPen(style().axis);
  const QRectF area(kMargin, kPageHeight - kMargin + 8.0, kPageWidth - 2 * kMargin, kFooter);
  painter.drawText(area, Qt::AlignLeft | Qt::AlignTop, QStringLiteral("koopinv report: %1").arg(name));
  painter.drawText(area, Qt::AlignRight | Qt::AlignTop, QStringLiteral("page %1 of %2").arg(page).arg(pages));
  painter.restore();
}

std::unique_ptr<QTextDocument> textDocument(const QString& html) {
  auto document = std::make_unique<QTextDocument>();
  document->setDefaultFont(styleFont(9.0));
  document->setDefaultStyleSheet(QStringLiteral("h1 { font-size: 20pt; } h2 { font-size: 14pt; } h3 { font-size: 11pt; } "
                                                "th { background-color: #eeeeee; } pre, tt { font-family: '%1'; font-size: 8pt; }")
                                     .arg(style().monoFamily));
  document->setDocumentMargin(0);
  document->setPageSize(QSizeF(kPageWidth - 2 * kMargin, kPageHeight - 2 * kMargin));
  document->setHtml(html);
  return document;
}

QByteArray reportPdf(const Report& report, const std::vector<FigureJob>& jobs) {
  const std::unique_ptr<QTextDocument> body = textDocument(bodyHtml(report));
  const std::unique_ptr<QTextDocument> closing = textDocument(reproducibilitySection(report));
  const int figurePages = static_cast<int>((jobs.size() + 1) / 2);
  const int pages = body->pageCount() + figurePages + closing->pageCount();

  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QPdfWriter writer(&buffer);
  configurePdfWriter(writer, QStringLiteral("koopinv report: %1").arg(report.name));
  writer.setPageSize(QPageSize(QPageSize::A4));
  QCPPainter painter;
  if (!painter.begin(&writer)) throw std::runtime_error("cannot start report.pdf");
  painter.setMode(QCPPainter::pmVectorized);
  painter.setMode(QCPPainter::pmNoCaching);
  int page = 0;
  const auto newPage = [&] {
    if (page > 0) writer.newPage();
    ++page;
  };
  const auto drawText = [&](QTextDocument& document) {
    const double height = kPageHeight - 2 * kMargin;
    for (int p = 0; p < document.pageCount(); ++p) {
      newPage();
      painter.save();
      painter.translate(kMargin, kMargin - p * height);
      document.drawContents(&painter, QRectF(0, p * height, kPageWidth - 2 * kMargin, height));
      painter.restore();
      footer(painter, page, pages, report.name);
    }
  };
  drawText(*body);
  const Style& s = style();
  const double width = kPageWidth - 2 * kMargin;
  const double scale = width / s.logicalSize.width();
  const double figureHeight = s.logicalSize.height() * scale;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const bool top = i % 2 == 0;
    if (top) newPage();
    const double y = kMargin + (top ? 0.0 : figureHeight + 70.0);
    if (jobs[i].image) {
      painter.drawImage(QRectF(kMargin, y, width, figureHeight), jobs[i].image(s.pngSize));
    } else {
      QCustomPlot plot;
      plot.resize(s.logicalSize);
      jobs[i].draw(plot);
      painter.save();
      painter.translate(kMargin, y);
      painter.scale(scale, scale);
      plot.toPainter(&painter, s.logicalSize.width(), s.logicalSize.height());
      painter.restore();
    }
    painter.save();
    painter.setFont(styleFont(8.5));
    painter.setPen(s.axis);
    painter.drawText(QRectF(kMargin, y + figureHeight + 6.0, width, 56.0), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
                     QStringLiteral("%1 (%2). %3").arg(jobs[i].stem, QStringLiteral("figure %1").arg(i + 1), jobs[i].caption));
    painter.restore();
    if (!top || i + 1 == jobs.size()) footer(painter, page, pages, report.name);
  }
  drawText(*closing);
  painter.end();
  return bytes;
}

/// The sidecar of one figure of the report.
QJsonObject sidecarJson(const Report& report, const FigureJob& job) {
  Sidecar sidecar{job.stem, job.caption, report.name, {}, job.data, report.software, static_cast<bool>(job.image)};
  for (const ReportRun* run : job.runs) sidecar.runs.push_back({run->id, run->study, run->seed});
  return sidecarJson(sidecar);
}

}  // namespace

QStringList renderReport(const Report& report, const QString& directory, FigureFormats formats) {
  if (report.runs.empty()) throw std::invalid_argument("a report needs at least one run");
  registerFonts();
  if (!QDir().mkpath(directory)) throw std::runtime_error("cannot create the folder " + directory.toStdString());
  const QDir dir(directory);
  // The files carry the time of the newest run, so they depend on the stored runs alone.
  QDateTime created = report.runs.front().finished;
  for (const ReportRun& run : report.runs) created = std::max(created, run.finished);

  const std::vector<FigureJob> jobs = figureJobs(report);
  QStringList written;
  if (formats != FigureFormats::png) {
    QByteArray pdf = reportPdf(report, jobs);
    pinPdfCreationDate(pdf, created);
    writeFileAtomically(dir.filePath(QStringLiteral("report.pdf")), pdf);
    written << dir.filePath(QStringLiteral("report.pdf"));
  }
  const Style& s = style();
  for (const FigureJob& job : jobs) {
    const QString png = dir.filePath(job.stem + QStringLiteral(".png"));
    const QString pdf = dir.filePath(job.stem + QStringLiteral(".pdf"));
    const QString sidecar = dir.filePath(job.stem + QStringLiteral(".json"));
    writeFileAtomically(sidecar, QJsonDocument(sidecarJson(report, job)).toJson(QJsonDocument::Indented));
    written << sidecar;
    if (job.image) {
      const QImage image = job.image(s.pngSize);
      if (formats != FigureFormats::pdf) {
        saveImagePng(image, png);
        written << png;
      }
      if (formats != FigureFormats::png) {
        saveImagePdf(image, pdf, s.logicalSize, job.caption, created);
        written << pdf;
      }
      continue;
    }
    QCustomPlot plot;
    plot.resize(s.logicalSize);
    job.draw(plot);
    if (formats != FigureFormats::pdf) {
      savePng(plot, png, s.pngSize);
      written << png;
    }
    if (formats != FigureFormats::png) {
      savePdf(plot, pdf, s.logicalSize, job.caption, created);
      written << pdf;
    }
  }
  return written;
}

}  // namespace koopinv::reports
