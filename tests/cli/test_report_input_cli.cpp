// SPDX-License-Identifier: GPL-3.0-or-later
// The input in every report, end to end: a study whose y_d rests until t = 20 s and whose
// store_series keeps one of two identical cases. The input's metrics (max_abs_u, max_abs_du_dt)
// are computed with the case, before store_series drops its series: the dropped case has them,
// equal to the kept one's, and the kept one's are those of its stored u. The input figure of the
// kept case, read by its pixels, draws that u and marks where y_d starts to move; report.pdf says
// that the dropped case's series were not stored. And a run without warnings (paper-nominal) has
// no warnings in its report.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/cli/input_figure_pixels.h"
#include "tests/cli/report_cli.h"
#include "tests/support/files.h"
#include "tests/support/images.h"
#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

namespace koopinv::testing::report_cli {
namespace {

/// The paper's plant on a smooth step from 0 to 1 over [20, 30] s, two cases that differ only by
/// their label, the series of "kept" stored and those of "dropped" not.
constexpr const char* kStudy = R"({
  "name": "input-preview",
  "seed": 1,
  "plant": {
    "A": [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-1, -4, -5.5, -3.5]],
    "B": [0, 0, 0, 1],
    "C": [-2, 1, 1, 0],
    "x0": [0, 0, 0, 0]
  },
  "relative_degree": 2,
  "reference": {"kind": "smooth-step", "from": 0, "to": 1, "start": 20, "end": 30},
  "operator": {"N": 10, "dt": 0.5},
  "simulation": {"step": 0.05, "identify_with": "foh", "track_with": "foh"},
  "identification": {"samples": {"first": 10, "step": 0.5, "count": 80}},
  "tracking": {"horizon": 60, "window": [10, 60]},
  "cases": [{"label": "kept"}, {"label": "dropped"}],
  "store_series": ["kept"]
})";

/// The metrics of each case of a run (`runs show --json` or `run --json`'s run), by label.
std::map<QString, QJsonObject> metricsByCase(const QJsonArray& cases) {
  std::map<QString, QJsonObject> metrics;
  for (const QJsonValue& c : cases) metrics[c[QStringLiteral("label")].toString()] = c[QStringLiteral("metrics")].toObject();
  return metrics;
}

TEST(ReportInput, TheInputsMetricsAreStoredWithTheirSeriesDroppedAndTheFigureDrawsTheStoredInput) {
  QTemporaryDir dir;
  const QString study = dir.filePath(QStringLiteral("input-preview.json"));
  writeFile(study, QByteArray(kStudy));
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--db"), db, QStringLiteral("--out"), QStringLiteral("D"),
                                             QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
  ASSERT_EQ(ids.size(), 1u);
  const std::int64_t id = ids.front();

  // As computed (--json) and as stored (runs show --json): the input's metrics of both cases,
  // the same numbers; the dropped case's equal the kept one's (the same case), so they were
  // computed from its u before store_series dropped it.
  const std::map<QString, QJsonObject> computed =
      metricsByCase(jsonObject(run.out)[QStringLiteral("runs")].toArray()[0][QStringLiteral("cases")].toArray());
  const Outcome shown = koopinvIn(dir.path(), {QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--json"),
                                               QStringLiteral("--db"), db});
  ASSERT_EQ(shown.exitCode, 0) << shown.err.toStdString();
  const std::map<QString, QJsonObject> stored = metricsByCase(jsonObject(shown.out)[QStringLiteral("run")][QStringLiteral("cases")].toArray());
  for (const char* name : {"max_abs_u", "max_abs_du_dt"}) {
    const QString metric = QLatin1String(name);
    for (const char* label : {"kept", "dropped"}) {
      ASSERT_TRUE(computed.at(QLatin1String(label))[metric].isDouble()) << label << " " << name;
      EXPECT_EQ(stored.at(QLatin1String(label))[metric].toDouble(), computed.at(QLatin1String(label))[metric].toDouble()) << label << " " << name;
    }
    EXPECT_EQ(stored.at(QStringLiteral("dropped"))[metric].toDouble(), stored.at(QStringLiteral("kept"))[metric].toDouble()) << name;
  }
  // The text summary and runs show name them too.
  EXPECT_TRUE(QString::fromUtf8(koopinvIn(dir.path(), {QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--db"), db}).out)
                  .contains(QStringLiteral("max_abs_u ")));

  // The stored series: the kept case's u, none of the dropped case's. Its metrics by hand: max |u|
  // and the largest |u_(k+1) - u_k| / 0.05.
  const auto series = exportedSeries(dir.path(), db, id);
  ASSERT_EQ(series.size(), 1u) << "only the kept case's series are stored";
  const std::vector<double>& u = series.at(QStringLiteral("kept")).at(QStringLiteral("u"));
  const std::vector<double>& t = series.at(QStringLiteral("kept")).at(QStringLiteral("t"));
  ASSERT_EQ(u.size(), 1201u);  // 0..60 s every 0.05 s: the whole horizon
  double peak = 0.0, slope = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    peak = std::max(peak, std::abs(u[k]));
    if (k + 1 < u.size()) slope = std::max(slope, std::abs(u[k + 1] - u[k]) / 0.05);
  }
  EXPECT_EQ(stored.at(QStringLiteral("kept"))[QStringLiteral("max_abs_u")].toDouble(), peak);
  EXPECT_NEAR(stored.at(QStringLiteral("kept"))[QStringLiteral("max_abs_du_dt")].toDouble(), slope, 1e-9 * slope);
  // The premise of the figure's mark: the preview. u moves before y_d does (t < 20 s).
  double before = 0.0;
  for (std::size_t k = 0; k < u.size() && t[k] < 20.0; ++k) before = std::max(before, std::abs(u[k]));
  ASSERT_GT(before, 1e-3 * peak) << "no preview before t = 20 s";

  // The report: one input figure, the kept case's; report.pdf says the dropped case's series were
  // not stored.
  const QString folder = dir.filePath(QStringLiteral("D/input-preview-%1").arg(id));
  QStringList inputs;
  for (const FigureName& f : figureStems(filesIn(folder), QStringLiteral(".png")))
    if (f.stem.endsWith(QStringLiteral("-input"))) inputs << f.stem;
  ASSERT_EQ(inputs.size(), 1) << inputs.join(QLatin1Char(' ')).toStdString();
  const QString text = pageTexts(QDir(folder).filePath(QStringLiteral("report.pdf")), TextLayout::drawn).join(QLatin1Char(' ')).simplified();
  EXPECT_TRUE(text.contains(QStringLiteral("the series of the entry (dropped) were not stored (store_series)"))) << text.right(2000).toStdString();

  // The sidecar: the stored u, bit for bit, and the peak the database holds.
  const std::optional<QByteArray> bytes = fileBytes(QDir(folder).filePath(inputs.front() + QStringLiteral(".json")));
  ASSERT_TRUE(bytes.has_value());
  std::vector<double> drawn;
  for (const auto& [name, values] : sidecarSeries(jsonObject(*bytes)))
    if (name == QStringLiteral("kept: u")) drawn = values;
  ASSERT_EQ(drawn, u);
  const double lo = *std::min_element(drawn.begin(), drawn.end()), hi = *std::max_element(drawn.begin(), drawn.end());
  EXPECT_EQ(std::max(std::abs(lo), std::abs(hi)), stored.at(QStringLiteral("kept"))[QStringLiteral("max_abs_u")].toDouble());

  // The PNG (two pixels per logical pixel) and the figure's PDF rasterised at 192 dpi (the same
  // size): the dashed line at t = 20 s, and the curve from max u's row to min u's.
  QTemporaryDir scratch;
  std::vector<std::pair<const char*, QImage>> images{{"PNG", loadPng(QDir(folder).filePath(inputs.front() + QStringLiteral(".png")))}};
  images.emplace_back("PDF", rasterise(QDir(folder).filePath(inputs.front() + QStringLiteral(".pdf")), 192, scratch.path()).at(0));
  for (const auto& [what, image] : images) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
    ASSERT_EQ(rgb.size(), QSize(1600, 1000)) << what;
    const PlotArea area = plotArea(rgb);
    const std::optional<double> mark = markColumn(rgb, area);
    ASSERT_TRUE(mark.has_value()) << what << ": no mark where y_d starts to move";
    EXPECT_NEAR(*mark, timeColumn(area, 0.0, 60.0, 20.0), 2.0) << what;
    const CurveExtent extent = inputCurveExtent(rgb, area);
    ASSERT_GE(extent.top, 0) << what;
    EXPECT_NEAR(extent.top, inputRow(area, lo, hi, hi) - 1.6, 3.0) << what;
    EXPECT_NEAR(extent.bottom, inputRow(area, lo, hi, lo) + 1.6, 3.0) << what;
  }
}

TEST(ReportInput, AReportOfARunWithoutWarningsSaysNothingOfWarnings) {
  QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-nominal"), QStringLiteral("--db"), db,
                                             QStringLiteral("--out"), QStringLiteral("D"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const QJsonObject computed = jsonObject(run.out)[QStringLiteral("runs")].toArray()[0].toObject();
  for (const QJsonValue& c : computed[QStringLiteral("cases")].toArray())
    ASSERT_TRUE(c[QStringLiteral("warnings")].toArray().isEmpty()) << "the premise: paper-nominal does not warn";
  const QString folder = dir.filePath(QStringLiteral("D/paper-nominal-%1").arg(runIds(jsonObject(run.out)).at(0)));
  const QString text = pageTexts(QDir(folder).filePath(QStringLiteral("report.pdf")), TextLayout::drawn).join(QLatin1Char(' ')).simplified();
  EXPECT_TRUE(text.contains(QStringLiteral("max |du/dt|"))) << "the metrics table has the input's columns";
  for (const char* absent : {"Warnings", "warnings", "not computed", "W1"})
    EXPECT_FALSE(text.contains(QLatin1String(absent))) << absent;
}

}  // namespace
}  // namespace koopinv::testing::report_cli
