// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What the tests of reports/compare share: images and files drawn here, sidecars built by hand
/// (their bytes written little-endian byte by byte, not with the codec under test), and the
/// message of a refused input.

#include <cstdint>
#include <cstring>
#include <functional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <QByteArray>
#include <QColor>
#include <QCryptographicHash>
#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonObject>
#include <QPainter>
#include <QPdfWriter>
#include <QString>

#include "tests/support/files.h"

// GoogleTest prints Qt's strings readably in failure messages (found by ADL).
QT_BEGIN_NAMESPACE
inline void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
QT_END_NAMESPACE

namespace koopinv::testing {

/// Writes `bytes` to `path`, creating its folder.
inline void writeFileIn(const QString& path, const QByteArray& bytes) {
  ASSERT_TRUE(QDir().mkpath(QFileInfo(path).absolutePath())) << path.toStdString();
  koopinv::testing::writeFile(path, bytes);
}

inline QImage filled(int w, int h, QColor colour, QImage::Format format = QImage::Format_RGB32) {
  QImage image(w, h, format);
  image.fill(colour);
  return image;
}

/// A PDF of one page a colour (each 200 x 100 pt, filled), written to `path`.
inline void writePdf(const QString& path, const std::vector<QColor>& pages) {
  ASSERT_TRUE(QDir().mkpath(QFileInfo(path).absolutePath()));
  QPdfWriter writer(path);
  writer.setResolution(72);
  writer.setPageSize(QPageSize(QSizeF(200, 100), QPageSize::Point));
  writer.setPageMargins(QMarginsF(0, 0, 0, 0));
  QPainter painter(&writer);
  for (std::size_t i = 0; i < pages.size(); ++i) {
    if (i > 0) writer.newPage();
    painter.fillRect(QRect(0, 0, 200, 100), pages[i]);
  }
  painter.end();
}

/// The little-endian bytes of 64-bit patterns.
inline QByteArray littleEndian(const std::vector<std::uint64_t>& bits) {
  QByteArray bytes;
  for (const std::uint64_t b : bits)
    for (int k = 0; k < 8; ++k) bytes.append(static_cast<char>((b >> (8 * k)) & 0xff));
  return bytes;
}

inline std::uint64_t bitsOf(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, 8);
  return bits;
}

/// A sidecar series of the given bytes, with their count and sha256.
inline QJsonObject seriesOfBytes(const QString& name, const QByteArray& bytes) {
  return QJsonObject{{QStringLiteral("name"), name},
                     {QStringLiteral("count"), static_cast<qint64>(bytes.size() / 8)},
                     {QStringLiteral("sha256"), QString::fromLatin1(QCryptographicHash::hash(bytes, QCryptographicHash::Sha256).toHex())},
                     {QStringLiteral("float64_le_base64"), QString::fromLatin1(bytes.toBase64())}};
}

inline QJsonObject seriesJson(const QString& name, const std::vector<double>& values) {
  std::vector<std::uint64_t> bits;
  for (const double v : values) bits.push_back(bitsOf(v));
  return seriesOfBytes(name, littleEndian(bits));
}

inline QJsonObject sidecar(const std::vector<std::pair<QString, std::vector<double>>>& series,
                           const QString& renderer = QStringLiteral("koopinv 0.1.0 (abc)")) {
  QJsonArray array;
  for (const auto& [name, values] : series) array.append(seriesJson(name, values));
  return QJsonObject{{QStringLiteral("figure"), QStringLiteral("fig1-tracking")},
                     {QStringLiteral("series"), array},
                     {QStringLiteral("renderer"), renderer},
                     {QStringLiteral("font"), QStringLiteral("DejaVu Sans 2.37")}};
}

/// The message of the exception of type E that `f` throws; empty when it throws none.
template <class E>
QString messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& error) {
    return QString::fromUtf8(error.what());
  }
  return QString();
}

}  // namespace koopinv::testing
