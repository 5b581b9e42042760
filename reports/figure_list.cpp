// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/figure_list.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <set>

#include "reports/base/figure_views.h"
#include "reports/figures/figures.h"
#include "reports/surface/surface_renderer.h"

namespace koopinv::reports {
namespace {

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

/// The marked start of y_d (referenceStart), as the sidecar of an input figure records it: one
/// value, the time; nothing when no start is marked.
void addStart(std::vector<PlottedSeries>& data, const QString& label, const Tracking& tracking) {
  if (const std::optional<double> start = referenceStart(tracking))
    data.push_back({label + QStringLiteral(": y_d starts to move at t"), Eigen::RowVectorXd::Constant(1, *start)});
}

/// The series of an entry's input figure: t, u and the marked start of y_d.
std::vector<PlottedSeries> inputData(const CaseResult& r) {
  const Tracking& t = r.tracking;
  const QString label = QString::fromStdString(r.label);
  std::vector<PlottedSeries> data{{label + QStringLiteral(": t"), t.t}, {label + QStringLiteral(": u"), t.u}};
  addStart(data, label, t);
  return data;
}

/// The series of one test reference's input figure: t of the longest entry, each entry's u, and
/// the marked start of y_d.
/// The entry of a test reference whose series reach furthest (a diverged one ends early).
const CaseView& longestOf(const ReferenceView& view) {
  return *std::max_element(view.entries.begin(), view.entries.end(), [](const CaseView& a, const CaseView& b) {
    return a.result->tracking.t.size() < b.result->tracking.t.size();
  });
}

std::vector<PlottedSeries> referenceInputData(const ReferenceView& view) {
  const CaseView& longest = longestOf(view);
  std::vector<PlottedSeries> data{{view.reference + QStringLiteral(": t"), longest.result->tracking.t}};
  for (const CaseView& e : view.entries) data.push_back({QString::fromStdString(e.result->label) + QStringLiteral(": u"), e.result->tracking.u});
  addStart(data, view.reference, longest.result->tracking);
  return data;
}

/// What an input figure's caption says of where y_d starts to move.
QString startText(const Tracking& tracking) {
  if (const std::optional<double> start = referenceStart(tracking))
    return QStringLiteral("; the dashed line marks t = %1 s, where y_d starts to move: the input before it is the preview of the "
                          "non-minimum-phase inverse")
        .arg(*start);
  return QStringLiteral("; y_d moves from t = 0, so no start is marked");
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

/// The grid of a sweep: N, dt and the error (row by row, dt slowest).
std::vector<PlottedSeries> sweepData(const SweepView& sweep) {
  Eigen::RowVectorXd N(static_cast<Eigen::Index>(sweep.N.size())), dt(static_cast<Eigen::Index>(sweep.dt.size()));
  for (std::size_t i = 0; i < sweep.N.size(); ++i) N(static_cast<Eigen::Index>(i)) = sweep.N[i];
  for (std::size_t i = 0; i < sweep.dt.size(); ++i) dt(static_cast<Eigen::Index>(i)) = sweep.dt[i];
  const Eigen::MatrixXd rowMajor = sweep.error.transpose();
  return {{QStringLiteral("N"), N}, {QStringLiteral("dt"), dt},
          {sweep.metric, Eigen::Map<const Eigen::RowVectorXd>(rowMajor.data(), rowMajor.size())}};
}

/// The figures of a report in their order (report.h), numbered as they are added; each add*
/// appends the figures of one kind for one run.
class FigureList {
 public:
  explicit FigureList(const Report& report) : report_(report) {}

  /// Every figure of the report.
  std::vector<FigureJob> jobs();

 private:
  QString stem(const QString& kind) { return QStringLiteral("fig%1-%2").arg(++number_).arg(kind); }
  /// A tracking and an error figure per entry with series; the captions are prefixed by the
  /// study's (StudyPresentation: "After the paper's Figure 1").
  void addTracking(const ReportRun& run, const QString& trackingCaption, const QString& errorCaption);
  /// Per test reference, every case on it: tracking and error.
  void addReferences(const ReportRun& run);
  /// The ridge trade-off of every regularised case.
  void addRegularisation(const ReportRun& run);
  /// The errors for each M, with the spread over the study's runs; `prefix` begins the caption.
  void addMonteCarlo(const ReportRun& run, const QString& prefix);
  /// A sweep over N and dt: the colour map and the lit surface.
  void addSweep(const ReportRun& run);
  /// A sweep over M of every run of the study.
  void addRepetitionSweep(const ReportRun& run);
  /// The identification diagnostics of the drawn cases.
  void addIdentifications(const ReportRun& run);
  /// The input u of the entries whose tracking the report draws: per test reference every case
  /// on it, otherwise one figure per entry whose series were kept.
  void addInputs(const ReportRun& run);

  const Report& report_;
  std::vector<FigureJob> jobs_;
  int number_ = 0;
  std::set<const ReportRun*> done_;  ///< runs whose tracking figures are drawn
};

std::vector<FigureJob> FigureList::jobs() {
  // The first run of each study is the one whose series are drawn; the others give spreads.
  std::vector<const ReportRun*> shown;
  std::set<QString> studies;
  for (const ReportRun& run : report_.runs)
    if (studies.insert(run.study).second) shown.push_back(&run);

  // First the figures a study's "report" member captions (the paper's Figures 1-3 for the paper's
  // studies): tracking and error, then Monte Carlo. A caption applies to the figures the run
  // draws anyway (below): it orders and prefixes them, it does not choose them.
  const auto tracked = [](const ReportRun& run) { return !hasTestReferences(run) && !isMonteCarlo(run); };
  for (const ReportRun* run : shown)
    if (tracked(*run) && run->presentation.draws()) addTracking(*run, run->presentation.trackingCaption, run->presentation.errorCaption);
  for (const ReportRun* run : shown)
    if (isMonteCarlo(*run) && !hasTestReferences(*run) && !run->presentation.monteCarloCaption.isEmpty())
      addMonteCarlo(*run, run->presentation.monteCarloCaption + QStringLiteral(": "));
  for (const ReportRun* run : shown) addSweep(*run);
  for (const ReportRun* run : shown) addRepetitionSweep(*run);
  for (const ReportRun* run : shown) {
    if (done_.count(run)) continue;
    if (hasTestReferences(*run)) {
      addReferences(*run);
    } else if (isMonteCarlo(*run)) {
      addMonteCarlo(*run, QString());
    } else {
      addTracking(*run, QString(), QString());
    }
  }
  for (const ReportRun* run : shown) addRegularisation(*run);
  for (const ReportRun* run : shown) addIdentifications(*run);
  // Last, so that the figures before keep the numbers (and file names) they had before koopinv
  // drew the inputs: koopinv compare matches figures by file name.
  for (const ReportRun* run : shown) addInputs(*run);
  return std::move(jobs_);
}

void FigureList::addTracking(const ReportRun& run, const QString& trackingCaption, const QString& errorCaption) {
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    if (!hasSeries(run.results[i])) continue;  // not kept (store_series)
    const CaseView view = caseView(run, i);
    const double bound = 0.05 * maxAbsDesired(run.results[i]);
    const QString prefix = trackingCaption.isEmpty() ? QString() : trackingCaption + QStringLiteral(": ");
    jobs_.push_back({stem(QStringLiteral("tracking")),
                     prefix + QStringLiteral("y, its noise-free part C x and y_d (%1, case %2).").arg(runCaption(view), view.label),
                     [view](QCustomPlot& p) { trackingFigure(p, view); }, {}, {&run}, trackingData(run.results[i], false)});
    jobs_.push_back({stem(QStringLiteral("error")),
                     QStringLiteral("%1the tracking error, measured and noise-free, with the bound 0.05 max |y_d| (%2, case %3).")
                         .arg(errorCaption.isEmpty() ? QString() : errorCaption + QStringLiteral(": "), runCaption(view), view.label),
                     [view, bound](QCustomPlot& p) { errorFigure(p, view, bound); }, {}, {&run}, trackingData(run.results[i], true)});
  }
  done_.insert(&run);
}

void FigureList::addReferences(const ReportRun& run) {
  for (const ReferenceView& view : referenceViewsOf(runCases(run))) {
    const CaseView& any = view.entries.front();
    jobs_.push_back({stem(QStringLiteral("reference-tracking")),
                     QStringLiteral("The test reference \"%1\": y_d and the noise-free output C x of every case (%2); the y axis "
                                    "is clipped around y_d, a diverged case is drawn up to its divergence.")
                         .arg(view.reference, runCaption(any)),
                     [view](QCustomPlot& p) { referenceTrackingFigure(p, view); }, {}, {&run}, referenceData(view, false)});
    jobs_.push_back({stem(QStringLiteral("reference-error")),
                     QStringLiteral("The noise-free tracking error |C x - y_d| on \"%1\" (log scale), every case, the window "
                                    "[%2, %3] s shaded (%4).")
                         .arg(view.reference)
                         .arg(any.windowBegin)
                         .arg(any.windowEnd)
                         .arg(runCaption(any)),
                     [view](QCustomPlot& p) { referenceErrorFigure(p, view); }, {}, {&run}, referenceData(view, true)});
  }
  done_.insert(&run);
}

void FigureList::addRegularisation(const ReportRun& run) {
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
    jobs_.push_back({stem(QStringLiteral("regularisation")),
                     QStringLiteral("Ridge regularisation of case %1 (%2): lambda = %3 relative to s1^2, %4. Left the criterion "
                                    "over the lambda grid, right the L-curve (residual against ||K_lambda||), the choice marked.")
                         .arg(c.label, runCaption(view), shortNumber(run.results[i].fit.lambda), rule),
                     [view, choice](QCustomPlot& p) { regularisationFigure(p, view, choice); }, {}, {&run}, regularisationData(view)});
  }
}

void FigureList::addMonteCarlo(const ReportRun& run, const QString& prefix) {
  MonteCarloView view;
  for (std::size_t i = 0; i < run.results.size(); ++i) view.curves.push_back(caseView(run, i));
  int runs = 0;
  for (const ReportRun& other : report_.runs) {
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
    for (const ReportRun& other : report_.runs)
      if (other.study == run.study && &other != &run) used.push_back(&other);
  }
  jobs_.push_back({stem(QStringLiteral("monte-carlo")),
                   prefix + QStringLiteral("the noise-free tracking error with K from disturbed data averaged over M repetitions (%1)%2.")
                                .arg(runCaption(view.curves.front()))
                                .arg(runs > 1 ? QStringLiteral("; right, max |C x - y_d| over the %1 runs of the study").arg(runs) : QString()),
                   [view](QCustomPlot& p) { monteCarloFigure(p, view); }, {}, used, data});
  done_.insert(&run);
}

void FigureList::addSweep(const ReportRun& run) {
  const std::vector<CaseView> views = runCases(run);
  if (const std::optional<SweepView> sweep = sweepOf(views)) {
    jobs_.push_back({stem(QStringLiteral("sweep")),
                     QStringLiteral("The error of every (N, dt) of the sweep (%1 points, %2), and against the preview N dt: "
                                    "it falls like e^(-N dt) (the right-half-plane zero at +1) down to a floor.")
                         .arg(views.size())
                         .arg(runCaption(views.front())),
                     [view = *sweep](QCustomPlot& p) { sweepFigure(p, view); }, {}, {&run}, sweepData(*sweep)});
    SurfaceData surface;
    surface.x.assign(sweep->N.begin(), sweep->N.end());
    surface.y = sweep->dt;
    surface.z = sweep->error;
    surface.xLabel = QStringLiteral("N");
    surface.yLabel = QStringLiteral("dt (s)");
    surface.zLabel = sweep->metric;
    surface.title = QStringLiteral("Theorem 1 as a surface: %1").arg(runCaption(sweep->first));
    jobs_.push_back({stem(QStringLiteral("surface")),
                     QStringLiteral("The same error as a lit surface over (N, dt), log scale (rendered with OSMesa)."), {},
                     [surface](QSize size) { return renderSurface(surface, size); }, {&run}, sweepData(*sweep)});
  }
}

void FigureList::addRepetitionSweep(const ReportRun& run) {
  if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report_, run.study))) {
    jobs_.push_back({stem(QStringLiteral("noise-sweep")),
                     QStringLiteral("Theorem 2 over noise levels (%1): the %2 against the repetitions M, log-log; per level the "
                                    "median over the %3 runs (seeds), the band between the quartiles, and dashed "
                                    "1/sqrt(M) through the median at the smallest M.")
                         .arg(run.study, sweep->metric)
                         .arg(sweep->runs),
                     [view = *sweep](QCustomPlot& p) { repetitionSweepFigure(p, view); }, {}, studyRuns(report_, run.study),
                     repetitionData(*sweep)});
  }
}

void FigureList::addIdentifications(const ReportRun& run) {
  const std::size_t identified = identifiedEntries(run).size();
  const std::vector<std::size_t> drawn = drawnIdentifications(run);
  for (const std::size_t i : drawn) {
    CaseView view = caseView(run, i);
    view.label = identifiedLabel(run, i);
    QString source;  // where O came from, when not from the study's simulated experiments
    if (run.measurement)
      source = QStringLiteral(", from %1 measured files").arg(run.measurement->files);
    QString sample;  // when the figures show a handful of the cases
    if (drawn.size() < identified)
      sample = QStringLiteral(" One of %1 representative cases of the %2 (see the note under the tables).").arg(drawn.size()).arg(identified);
    jobs_.push_back({stem(QStringLiteral("identification")),
                     QStringLiteral("Identification of %1, case %2%3: singular values of O with the rank threshold, and the entries of K by shift.%4")
                         .arg(runCaption(view), view.label, source, sample),
                     [view](QCustomPlot& p) { diagnosticsFigure(p, view); }, {}, {&run},
                     {{view.label + QStringLiteral(": singular values"), run.results[i].fit.singularValues.transpose()},
                     {view.label + QStringLiteral(": K"), run.results[i].fit.K.transpose()}}});
  }
}

void FigureList::addInputs(const ReportRun& run) {
  if (hasTestReferences(run)) {
    for (const ReferenceView& view : referenceViewsOf(runCases(run))) {
      const CaseView& any = view.entries.front();
      jobs_.push_back({stem(QStringLiteral("reference-input")),
                       QStringLiteral("The inputs u on the test reference \"%1\" over the whole horizon, every case (%2)%3; the y "
                                      "axis spans the inputs that did not diverge.")
                           .arg(view.reference, runCaption(any), startText(longestOf(view).result->tracking)),
                       [view](QCustomPlot& p) { referenceInputFigure(p, view); }, {}, {&run}, referenceInputData(view)});
    }
    return;
  }
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    const CaseResult& r = run.results[i];
    if (!hasSeries(r) || r.status == CaseStatus::identified) continue;  // not kept (store_series), or nothing tracked
    const CaseView view = caseView(run, i);
    jobs_.push_back({stem(QStringLiteral("input")),
                     QStringLiteral("The input u applied to the plant over the whole horizon (%1, case %2)%3.")
                         .arg(runCaption(view), view.label, startText(r.tracking)),
                     [view](QCustomPlot& p) { inputFigure(p, view); }, {}, {&run}, inputData(r)});
  }
}

}  // namespace

std::vector<FigureJob> figureJobs(const Report& report) { return FigureList(report).jobs(); }

}  // namespace koopinv::reports
