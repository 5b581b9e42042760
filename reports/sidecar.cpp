// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/sidecar.h"

#include <cmath>
#include <limits>

#include <QJsonArray>

#include <qcustomplot.h>

#include "common/files.h"
#include "common/float64_bytes.h"
#include "reports/style.h"

namespace koopinv::reports {

QJsonObject sidecarJson(const Sidecar& sidecar) {
  QJsonArray runs;
  for (const SidecarRun& run : sidecar.runs)
    runs.append(QJsonObject{{QStringLiteral("run_id"), static_cast<qint64>(run.runId)},
                            {QStringLiteral("study"), run.study},
                            {QStringLiteral("seed"), static_cast<qint64>(run.seed)}});
  QJsonArray series;
  for (const PlottedSeries& s : sidecar.series) {
    const QByteArray bytes = QByteArray::fromStdString(float64Bytes(s.values));
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo, sum = 0.0;
    Eigen::Index finite = 0;
    for (Eigen::Index i = 0; i < s.values.size(); ++i) {
      const double v = s.values(i);
      if (!std::isfinite(v)) continue;
      lo = finite ? std::min(lo, v) : v;
      hi = finite ? std::max(hi, v) : v;
      sum += v;
      ++finite;
    }
    const auto number = [](double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(); };
    series.append(QJsonObject{{QStringLiteral("name"), s.name},
                              {QStringLiteral("count"), static_cast<qint64>(s.values.size())},
                              {QStringLiteral("sha256"), sha256Hex(bytes)},
                              {QStringLiteral("min"), number(lo)},
                              {QStringLiteral("max"), number(hi)},
                              {QStringLiteral("mean"), number(finite ? sum / static_cast<double>(finite) : std::nan(""))},
                              {QStringLiteral("float64_le_base64"), QString::fromLatin1(bytes.toBase64())}});
  }
  const Style& s = style();
  return QJsonObject{{QStringLiteral("figure"), sidecar.figure},
                     {QStringLiteral("kind"), sidecar.figure.section(QLatin1Char('-'), 1)},
                     {QStringLiteral("caption"), sidecar.caption},
                     {QStringLiteral("report"), sidecar.report},
                     {QStringLiteral("runs"), runs},
                     {QStringLiteral("series"), series},
                     {QStringLiteral("png_size"), QJsonArray{s.pngSize.width(), s.pngSize.height()}},
                     {QStringLiteral("renderer"), sidecar.renderer},
                     {QStringLiteral("font"), QStringLiteral("%1 %2").arg(s.family, s.fontVersion)},
                     {QStringLiteral("qt_version"), QString::fromLatin1(qVersion())},
                     {QStringLiteral("qcustomplot_version"), QStringLiteral(QCUSTOMPLOT_VERSION_STR)},
                     {QStringLiteral("rasteriser"), sidecar.raster ? QStringLiteral("OSMesa (llvmpipe)") : QStringLiteral("Qt raster (QCustomPlot)")}};
}

}  // namespace koopinv::reports
