// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A report folder as the tests read it (reports/report.h): its files, the figures' stems
/// (fig<k>-<kind>, numbered in order) and the series a figure's sidecar <figure>.json records.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <QByteArray>
#include <QDir>
#include <QJsonArray>
#include <QJsonObject>
#include <QRegularExpression>
#include <QString>
#include <QStringList>
#include <QtEndian>

namespace koopinv::testing {

/// The names of the files in `dir`, sorted; empty when there is no such folder.
inline QStringList filesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::Files | QDir::NoDotAndDotDot | QDir::Hidden, QDir::Name);
}

/// "fig1-tracking" for fig1-tracking.png.
struct FigureName {
  int number = 0;
  QString stem;
};

/// The figure stems among `names` (from the files with `suffix`), in figure order.
inline std::vector<FigureName> figureStems(const QStringList& names, const QString& suffix) {
  static const QRegularExpression pattern(QStringLiteral("^fig(\\d+)-[a-z-]+$"));
  std::vector<FigureName> stems;
  for (const QString& name : names) {
    if (!name.endsWith(suffix)) continue;
    const QString stem = name.chopped(suffix.size());
    const QRegularExpressionMatch match = pattern.match(stem);
    if (match.hasMatch()) stems.push_back({match.captured(1).toInt(), stem});
  }
  std::sort(stems.begin(), stems.end(), [](const FigureName& a, const FigureName& b) { return a.number < b.number; });
  return stems;
}

/// The values of one series of a sidecar (float64_le_base64), bit for bit.
inline std::vector<double> sidecarValues(const QJsonObject& series) {
  const QByteArray bytes = QByteArray::fromBase64(series[QStringLiteral("float64_le_base64")].toString().toLatin1());
  EXPECT_EQ(bytes.size() % 8, 0) << series[QStringLiteral("name")].toString().toStdString();
  std::vector<double> values(static_cast<std::size_t>(bytes.size() / 8));
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::uint64_t bits = qFromLittleEndian<std::uint64_t>(bytes.constData() + 8 * i);
    std::memcpy(&values[i], &bits, 8);
  }
  EXPECT_EQ(static_cast<qint64>(values.size()), series[QStringLiteral("count")].toInteger(-1))
      << series[QStringLiteral("name")].toString().toStdString();
  return values;
}

/// The series a figure's sidecar records, by name, in its order.
inline std::vector<std::pair<QString, std::vector<double>>> sidecarSeries(const QJsonObject& sidecar) {
  std::vector<std::pair<QString, std::vector<double>>> series;
  for (const QJsonValue& s : sidecar[QStringLiteral("series")].toArray())
    series.emplace_back(s[QStringLiteral("name")].toString(), sidecarValues(s.toObject()));
  return series;
}

}  // namespace koopinv::testing
