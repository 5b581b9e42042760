// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/base/figure_export.h"

#include <functional>
#include <stdexcept>

#include <QBuffer>
#include <QImage>
#include <QPdfWriter>

#include <qcustomplot.h>

#include "common/files.h"

namespace koopinv::reports {

void savePng(QCustomPlot& plot, const QString& path, QSize pixels) {
  const QPixmap image = plot.toPixmap(pixels.width() / 2, pixels.height() / 2, 2.0);
  if (image.width() != pixels.width() || image.height() != pixels.height())
    throw std::runtime_error("the figure rendered at the wrong size for " + path.toStdString());
  saveImagePng(image.toImage(), path);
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

/// A one-page PDF of `logical` pixels at 96 dpi, its page painted by `paint`.
void writeOnePagePdf(const QString& path, QSize logical, const QString& title, const QDateTime& created,
                     const std::function<void(QCPPainter&)>& paint) {
  QByteArray bytes;
  {
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    QPdfWriter writer(&buffer);
    configurePdfWriter(writer, title);
    writer.setPageSize(QPageSize(QSizeF(logical.width() * 72.0 / 96.0, logical.height() * 72.0 / 96.0), QPageSize::Point,
                                 QString(), QPageSize::ExactMatch));
    QCPPainter painter;
    if (!painter.begin(&writer)) throw std::runtime_error("cannot start the PDF for " + path.toStdString());
    painter.setMode(QCPPainter::pmVectorized);
    painter.setMode(QCPPainter::pmNoCaching);
    paint(painter);
    painter.end();
  }
  pinPdfCreationDate(bytes, created);
  writeFileAtomically(path, bytes);
}

}  // namespace

void savePdf(QCustomPlot& plot, const QString& path, QSize logical, const QString& title, const QDateTime& created) {
  writeOnePagePdf(path, logical, title, created,
                  [&](QCPPainter& painter) { plot.toPainter(&painter, logical.width(), logical.height()); });
}

void saveImagePng(const QImage& image, const QString& path) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw std::runtime_error("cannot encode the PNG for " + path.toStdString());
  writeFileAtomically(path, bytes);
}

void saveImagePdf(const QImage& image, const QString& path, QSize logical, const QString& title, const QDateTime& created) {
  writeOnePagePdf(path, logical, title, created, [&](QCPPainter& painter) {
    painter.drawImage(QRectF(0, 0, logical.width(), logical.height()), image);
  });
}

}  // namespace koopinv::reports
