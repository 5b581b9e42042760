// SPDX-License-Identifier: GPL-3.0-or-later
// The pages of each run: the title page, the plant, the settings, and the reproducibility block.

#include "reports/pages/pages.h"

#include <algorithm>

#include <QStringList>

#include "core/number_text.h"
#include "reports/pages/html.h"

namespace koopinv::reports::pages {
namespace {

/// The code version, saying when the build's tree had uncommitted changes (git describe marks
/// that with -dirty already; a build without git does not).
QString codeText(const ReportRun& run) {
  const bool marked = run.provenance.codeVersion.endsWith(QStringLiteral("-dirty"));
  return run.provenance.codeVersion + (run.provenance.codeDirty && !marked ? QStringLiteral(" (uncommitted changes)") : QString());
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

}  // namespace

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
                .arg(run.provenance.started.toUTC().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss")),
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

QString reproducibilitySection(const Report& report) {
  QString html = QStringLiteral("<h2>Reproducibility</h2><p>The same study and seed give the same numbers, bit for bit, on any "
                                "thread count. To replay a run:</p><table border=\"1\" cellpadding=\"2\" style=\"%1\">"
                                "<tr><th>run</th><th>replay</th><th>made by</th></tr>")
                     .arg(QLatin1String(kTableStyle));
  for (const ReportRun& run : report.runs)
    html += QStringLiteral("<tr><td>%1</td><td><tt>%2</tt></td><td><tt>%3</tt></td></tr>").arg(run.id).arg(esc(run.replay), esc(run.provenance.command));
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
                .arg(esc(codeText(run)), esc(run.provenance.eigenVersion),
                     esc(run.provenance.qtVersion), esc(run.provenance.sqliteVersion), esc(run.provenance.compiler), esc(run.provenance.host), number(run.provenance.wallSeconds, 3),
                     number(run.provenance.computeSeconds, 3))
                .arg(run.provenance.threads);
  }
  return html + QStringLiteral("</table>");
}

}  // namespace koopinv::reports::pages
