// SPDX-License-Identifier: GPL-3.0-or-later
// encodePng (reports/base/figure_export.h): lossless in every image format, the colour type
// following the image's alpha, the pixel density kept, and the same bytes every time and on
// every thread. The files are read back by Qt's own PNG reader (libpng), which checks the CRC
// of every critical chunk (IHDR, IDAT, IEND) and drops an ancillary one (pHYs) whose CRC is
// wrong: a wrong CRC fails the load or the density check.

#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <QBuffer>
#include <QImage>
#include <QLinearGradient>
#include <QPainter>

#include "reports/base/figure_export.h"
#include "tests/support/images.h"

namespace koopinv::reports {
namespace {

using koopinv::testing::differingPixels;

/// An image of odd size with every kind of pixel a figure has: a gradient (many colours),
/// antialiased curves (partial coverage), flat white, and an alpha that varies across it.
QImage pattern(int width, int height) {
  QImage image(width, height, QImage::Format_ARGB32);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image.setPixel(x, y, qRgba((7 * x) % 256, (5 * y) % 256, (x * y) % 256, (x < width / 3) ? 255 : (3 * x + y) % 256));
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  QLinearGradient gradient(0, 0, width, height);
  gradient.setColorAt(0.0, QColor(0, 114, 178));
  gradient.setColorAt(1.0, QColor(213, 94, 0, 120));
  painter.fillRect(QRectF(width * 0.5, 0, width * 0.5, height * 0.5), gradient);
  painter.fillRect(QRectF(0, height * 0.6, width * 0.4, height * 0.4), Qt::white);
  painter.setPen(QPen(QColor(0, 158, 115), 1.6));
  for (int k = 0; k < 12; ++k) painter.drawLine(QPointF(0.3 * k, height - 1.7 * k), QPointF(width - 0.9 * k, 2.3 * k));
  painter.end();
  return image;
}

QImage decoded(const QByteArray& png) {
  QImage image;
  EXPECT_TRUE(image.loadFromData(png, "PNG")) << "Qt's reader refuses the PNG";
  return image;
}

std::uint32_t bigEndian(const QByteArray& bytes, qsizetype at) {
  std::uint32_t value = 0;
  for (qsizetype i = at; i < at + 4; ++i) value = (value << 8) | static_cast<std::uint8_t>(bytes[i]);
  return value;
}

TEST(EncodePng, DecodesToTheSamePixelsInEveryFormat) {
  const QImage source = pattern(97, 61);
  for (const QImage::Format format : {QImage::Format_RGB32, QImage::Format_ARGB32, QImage::Format_ARGB32_Premultiplied,
                                      QImage::Format_RGB888, QImage::Format_RGBA8888, QImage::Format_RGB16,
                                      QImage::Format_Grayscale8, QImage::Format_Indexed8}) {
    const QImage image = source.convertToFormat(format);
    const QByteArray png = encodePng(image);
    const QImage back = decoded(png);
    ASSERT_EQ(back.size(), image.size()) << "format " << format;
    // The pixels as the image holds them, alpha not premultiplied; opaque formats as RGB.
    const QImage::Format compared = image.hasAlphaChannel() ? QImage::Format_ARGB32 : QImage::Format_RGB32;
    EXPECT_EQ(differingPixels(back.convertToFormat(compared), image.convertToFormat(compared)), 0) << "format " << format;
    EXPECT_EQ(back.hasAlphaChannel(), image.hasAlphaChannel()) << "format " << format;
    // IHDR: the size, 8 bits per channel, colour type 6 (RGBA) with alpha, else 2 (RGB).
    EXPECT_EQ(png.left(8), QByteArray("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.mid(12, 4), QByteArray("IHDR"));
    EXPECT_EQ(bigEndian(png, 16), 97u);
    EXPECT_EQ(bigEndian(png, 20), 61u);
    EXPECT_EQ(int(png[24]), 8);
    EXPECT_EQ(int(png[25]), image.hasAlphaChannel() ? 6 : 2) << "format " << format;
  }
}

TEST(EncodePng, OnePixelChangedIsAnotherFile) {
  QImage image = pattern(64, 40).convertToFormat(QImage::Format_RGB32);
  const QByteArray before = encodePng(image);
  image.setPixel(31, 17, qRgb(1, 2, 3));
  const QByteArray after = encodePng(image);
  EXPECT_NE(before, after);
  EXPECT_EQ(decoded(after).pixel(31, 17), qRgb(1, 2, 3));
  EXPECT_NE(decoded(before).pixel(31, 17), qRgb(1, 2, 3));
}

TEST(EncodePng, KeepsThePixelDensity) {
  QImage image = pattern(40, 30).convertToFormat(QImage::Format_RGB32);
  image.setDotsPerMeterX(3780);  // 96 dpi, as Qt's offscreen screen gives figures
  image.setDotsPerMeterY(2000);
  const QImage back = decoded(encodePng(image));
  EXPECT_EQ(back.dotsPerMeterX(), 3780);
  EXPECT_EQ(back.dotsPerMeterY(), 2000);
}

TEST(EncodePng, SameBytesEveryTimeAndOnEveryThread) {
  // A figure-sized image (1600 x 1000: the buffer each thread keeps is reused at this size).
  QImage figure(1600, 1000, QImage::Format_RGB32);
  figure.fill(Qt::white);
  QPainter painter(&figure);
  painter.drawImage(QRect(100, 80, 1400, 840), pattern(350, 210));
  painter.end();
  const QByteArray first = encodePng(figure);
  EXPECT_EQ(encodePng(pattern(33, 21)).size() > 0, true);  // another size between the two
  EXPECT_EQ(encodePng(figure), first);
  std::vector<QByteArray> onThreads(3);
  std::vector<std::thread> threads;
  for (QByteArray& bytes : onThreads) threads.emplace_back([&bytes, &figure] { bytes = encodePng(figure); });
  for (std::thread& thread : threads) thread.join();
  for (const QByteArray& bytes : onThreads) EXPECT_EQ(bytes, first);
  EXPECT_EQ(differingPixels(decoded(first).convertToFormat(QImage::Format_RGB32), figure), 0);
}

TEST(EncodePng, CompressesAFigure) {
  // White with a few curves, as most of a figure is: the 4.8 MB of rows deflate to a few
  // percent (measured 76,682 bytes, 1.6%; 5% leaves room for another zlib). Stored rows
  // (level 0) would be 100%.
  QImage figure(1600, 1000, QImage::Format_RGB32);
  figure.fill(Qt::white);
  QPainter painter(&figure);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(QPen(QColor(213, 94, 0), 3.2));
  for (int k = 0; k < 5; ++k) painter.drawLine(QPointF(50, 100 + 150 * k), QPointF(1550, 900 - 130 * k));
  painter.end();
  EXPECT_LT(encodePng(figure).size(), 0.05 * 1600 * 1000 * 3);
}

TEST(EncodePng, ANullImageIsRefused) { EXPECT_THROW(encodePng(QImage()), std::invalid_argument); }

}  // namespace
}  // namespace koopinv::reports
