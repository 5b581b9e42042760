// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/base/sidecar.h"

#include <cmath>
#include <limits>
#include <map>

#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>

#include <qcustomplot.h>

#include "common/errors.h"
#include "common/files.h"
#include "common/float64_bytes.h"
#include "reports/base/style.h"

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

std::vector<SidecarSeries> sidecarSeries(const QJsonObject& sidecar, const QString& where) {
  const auto fail = [&](const QString& reason) { throw InputError(where, reason); };
  const QJsonValue list = sidecar.value(QStringLiteral("series"));
  if (!list.isArray()) fail(QStringLiteral("not a koopinv figure sidecar (expected a \"series\" array)"));
  std::vector<SidecarSeries> series;
  std::map<QString, int> seen;
  const QJsonArray array = list.toArray();
  for (qsizetype i = 0; i < array.size(); ++i) {
    const QString field = QStringLiteral("series[%1]").arg(i);
    const QJsonObject s = array[i].toObject();
    if (!array[i].isObject()) fail(field + QStringLiteral(": expected an object"));
    if (!s.value(QStringLiteral("name")).isString()) fail(field + QStringLiteral(".name: expected a string"));
    const QJsonValue count = s.value(QStringLiteral("count"));
    const double n = count.toDouble(-1.0);
    if (!count.isDouble() || n < 0 || n != std::floor(n) || n > 1e12)
      fail(field + QStringLiteral(".count: expected a non-negative integer"));
    const QJsonValue encoded = s.value(QStringLiteral("float64_le_base64"));
    if (!encoded.isString()) fail(field + QStringLiteral(".float64_le_base64: expected a base64 string"));
    const QByteArray::FromBase64Result decoded =
        QByteArray::fromBase64Encoding(encoded.toString().toLatin1(), QByteArray::AbortOnBase64DecodingErrors);
    if (!decoded) fail(field + QStringLiteral(".float64_le_base64: not valid base64"));
    const qint64 expected = 8 * static_cast<qint64>(n);
    if (decoded.decoded.size() != expected)
      fail(field + QStringLiteral(".float64_le_base64: holds %1 bytes, expected 8 x count = %2").arg(decoded.decoded.size()).arg(expected));
    const QJsonValue hash = s.value(QStringLiteral("sha256"));
    if (hash.isString() && hash.toString() != sha256Hex(*decoded))
      fail(field + QStringLiteral(".sha256: does not match the values of float64_le_base64 (was the sidecar edited?)"));
    SidecarSeries out;
    out.name = s.value(QStringLiteral("name")).toString();
    // Two series of one name are told apart by their order.
    if (const int k = ++seen[out.name]; k > 1) out.name += QStringLiteral(" (%1)").arg(k);
    out.bytes = *decoded;
    out.values = fromFloat64Bytes(out.bytes.constData(), static_cast<std::size_t>(out.bytes.size()));
    series.push_back(std::move(out));
  }
  return series;
}

QJsonObject readSidecar(const QString& path) {
  const QByteArray bytes = readNamedFile(path);
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  if (error.error != QJsonParseError::NoError)
    throw InputError(path, QStringLiteral("not a JSON document (%1 at byte %2)").arg(error.errorString()).arg(error.offset));
  if (!document.isObject()) throw InputError(path, QStringLiteral("not a koopinv figure sidecar (expected a JSON object)"));
  sidecarSeries(document.object(), path);
  return document.object();
}

QString sidecarPath(const QString& figurePath) {
  const QString suffix = QFileInfo(figurePath).suffix();
  return suffix.isEmpty() ? figurePath + QStringLiteral(".json")
                          : figurePath.left(figurePath.size() - suffix.size()) + QStringLiteral("json");
}


}  // namespace koopinv::reports
