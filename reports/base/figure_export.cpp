// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/base/figure_export.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>

#include <QBuffer>
#include <QImage>
#include <QPdfWriter>

#include <qcustomplot.h>

#include "common/files.h"

namespace koopinv::reports {
namespace {

/// The CRC-32 of PNG chunks (ISO 3309, polynomial 0xEDB88320), one table, made at compile time.
constexpr std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}();

void appendBigEndian(QByteArray& bytes, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) bytes.append(static_cast<char>((value >> shift) & 0xFFu));
}

/// Appends the chunk `type` holding `data`: length, type, data, CRC of type and data.
void appendChunk(QByteArray& png, const char (&type)[5], const char* data, qsizetype size) {
  appendBigEndian(png, static_cast<std::uint32_t>(size));
  const qsizetype start = png.size();
  png.append(type, 4);
  png.append(data, size);
  std::uint32_t crc = 0xFFFFFFFFu;
  for (qsizetype i = start; i < png.size(); ++i) crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(png[i])) & 0xFFu] ^ (crc >> 8);
  appendBigEndian(png, crc ^ 0xFFFFFFFFu);
}

}  // namespace

QByteArray encodePng(const QImage& image) {
  if (image.isNull()) throw std::invalid_argument("encodePng: a null image");
  const bool alpha = image.hasAlphaChannel();
  const QImage::Format format = alpha ? QImage::Format_ARGB32 : QImage::Format_RGB32;
  const QImage source = image.format() == format ? image : image.convertToFormat(format);
  const qsizetype width = source.width(), height = source.height(), rowBytes = (alpha ? 4 : 3) * width;
  // The rows as PNG stores them, each after its filter type: 0 (None) on every row, since plots
  // are flat colours that deflate finds as they are. The buffer is kept for the next image of
  // the thread: a fresh one of 4.8 MB costs more in page faults than its filling.
  thread_local QByteArray filtered;
  filtered.resize(height * (rowBytes + 1));
  for (qsizetype y = 0; y < height; ++y) {
    auto* out = reinterpret_cast<uchar*>(filtered.data() + y * (rowBytes + 1));
    const auto* in = reinterpret_cast<const QRgb*>(source.constScanLine(static_cast<int>(y)));
    *out++ = 0;
    for (qsizetype x = 0; x < width; ++x) {
      *out++ = static_cast<uchar>(qRed(in[x]));
      *out++ = static_cast<uchar>(qGreen(in[x]));
      *out++ = static_cast<uchar>(qBlue(in[x]));
      if (alpha) *out++ = static_cast<uchar>(qAlpha(in[x]));
    }
  }
  // qCompress writes the input's length (4 bytes, big-endian) before the zlib stream.
  const QByteArray compressed = qCompress(filtered, kPngCompressionLevel);
  if (compressed.size() <= 4) throw std::runtime_error("cannot compress the PNG image data");

  QByteArray png("\x89PNG\r\n\x1a\n", 8);
  QByteArray header;
  appendBigEndian(header, static_cast<std::uint32_t>(width));
  appendBigEndian(header, static_cast<std::uint32_t>(height));
  header.append(char(8));                // bits per channel
  header.append(char(alpha ? 6 : 2));   // colour type: RGBA or RGB
  header.append(3, char(0));            // deflate, adaptive filtering, not interlaced
  appendChunk(png, "IHDR", header.constData(), header.size());
  if (image.dotsPerMeterX() > 0 && image.dotsPerMeterY() > 0) {
    QByteArray density;
    appendBigEndian(density, static_cast<std::uint32_t>(image.dotsPerMeterX()));
    appendBigEndian(density, static_cast<std::uint32_t>(image.dotsPerMeterY()));
    density.append(char(1));  // per metre
    appendChunk(png, "pHYs", density.constData(), density.size());
  }
  appendChunk(png, "IDAT", compressed.constData() + 4, compressed.size() - 4);
  appendChunk(png, "IEND", nullptr, 0);
  return png;
}

void rasterFigure(QCustomPlot& plot, QImage& image, QSize pixels) {
  if (image.size() != pixels || image.format() != QImage::Format_RGB32) image = QImage(pixels, QImage::Format_RGB32);
  // As QCustomPlot::toPixmap(width / 2, height / 2, 2.0) draws (white first: the figures'
  // background is solid white, layout() in figures/plot_helpers.cpp), into the caller's image.
  image.fill(Qt::white);
  QCPPainter painter(&image);
  if (!painter.isActive()) throw std::runtime_error("cannot draw the figure's image");
  painter.setMode(QCPPainter::pmNonCosmetic);
  painter.scale(2.0, 2.0);
  plot.toPainter(&painter, pixels.width() / 2, pixels.height() / 2);
}

void savePng(QCustomPlot& plot, const QString& path, QSize pixels) {
  QImage image;
  rasterFigure(plot, image, pixels);
  saveImagePng(image, path);
}

void paintFigure(QCustomPlot& plot, QCPPainter& painter, const QRectF& box, QSize logical) {
  painter.save();
  painter.translate(box.topLeft());
  const double scale = box.width() / logical.width();
  painter.scale(scale, scale);
  plot.toPainter(&painter, logical.width(), logical.height());
  painter.restore();
}

void pinPdfCreationDate(QByteArray& pdf, const QDateTime& created) {
  // Qt writes (D:YYYYMMDDHHmmSS) followed by its local zone: Z, or +HH'MM' / -HH'MM'. The date is
  // written in UTC, with the zone Z or +00'00' (the same length as Qt's), and the whole field is
  // checked before a byte is written.
  const QByteArray key("/CreationDate (D:");
  const qsizetype at = pdf.indexOf(key);
  if (at < 0) throw std::runtime_error("the PDF has no /CreationDate");
  const qsizetype start = at + key.size();
  const auto digit = [&](qsizetype i) { return i < pdf.size() && std::isdigit(static_cast<unsigned char>(pdf[i])); };
  for (qsizetype i = start; i < start + 14; ++i)
    if (!digit(i)) throw std::runtime_error("the PDF's /CreationDate is not in the expected form");
  const qsizetype zone = start + 14;
  qsizetype zoneLength = 0;
  if (zone < pdf.size() && pdf[zone] == 'Z') {
    zoneLength = 1;
  } else if (zone + 7 <= pdf.size() && (pdf[zone] == '+' || pdf[zone] == '-') && digit(zone + 1) && digit(zone + 2) &&
             pdf[zone + 3] == '\'' && digit(zone + 4) && digit(zone + 5) && pdf[zone + 6] == '\'') {
    zoneLength = 7;
  } else {
    throw std::runtime_error("the PDF's /CreationDate has a time zone in an unexpected form");
  }
  const QByteArray digits = created.toUTC().toString(QStringLiteral("yyyyMMddHHmmss")).toLatin1();
  const QByteArray utc = zoneLength == 1 ? QByteArray("Z") : QByteArray("+00'00'");
  pdf.replace(start, 14, digits);
  pdf.replace(zone, zoneLength, utc);
}

void configurePdfWriter(QPdfWriter& writer, const QString& title) {
  writer.setResolution(96);
  writer.setCreator(QStringLiteral("koopinv"));
  writer.setTitle(title);
  writer.setPageMargins(QMarginsF(0, 0, 0, 0));
}

namespace {

/// A one-page PDF of `logical` pixels at 96 dpi, its page painted by `paint`, dated `created`.
QByteArray onePagePdf(QSize logical, const QString& title, const QDateTime& created, const std::function<void(QCPPainter&)>& paint) {
  QByteArray bytes;
  {
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter writer(&buffer);
    configurePdfWriter(writer, title);
    writer.setPageSize(QPageSize(QSizeF(logical.width() * 72.0 / 96.0, logical.height() * 72.0 / 96.0), QPageSize::Point,
                                 QString(), QPageSize::ExactMatch));
    QCPPainter painter;
    if (!painter.begin(&writer)) throw std::runtime_error("cannot start the PDF of the figure " + title.toStdString());
    painter.setMode(QCPPainter::pmVectorized);
    painter.setMode(QCPPainter::pmNoCaching);
    paint(painter);
    painter.end();
  }
  pinPdfCreationDate(bytes, created);
  return bytes;
}

}  // namespace

QByteArray plotPdf(QCustomPlot& plot, QSize logical, const QString& title, const QDateTime& created) {
  return onePagePdf(logical, title, created, [&](QCPPainter& painter) { plot.toPainter(&painter, logical.width(), logical.height()); });
}

QByteArray imagePdf(const QImage& image, QSize logical, const QString& title, const QDateTime& created) {
  return onePagePdf(logical, title, created, [&](QCPPainter& painter) {
    painter.drawImage(QRectF(0, 0, logical.width(), logical.height()), image);
  });
}

void savePdf(QCustomPlot& plot, const QString& path, QSize logical, const QString& title, const QDateTime& created) {
  writeFileAtomically(path, plotPdf(plot, logical, title, created));
}

void saveImagePng(const QImage& image, const QString& path) {
  if (image.isNull()) throw std::runtime_error("cannot encode the PNG for " + path.toStdString() + ": the image is empty");
  writeFileAtomically(path, encodePng(image));
}

void saveImagePdf(const QImage& image, const QString& path, QSize logical, const QString& title, const QDateTime& created) {
  writeFileAtomically(path, imagePdf(image, logical, title, created));
}

}  // namespace koopinv::reports
