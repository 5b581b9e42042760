// SPDX-License-Identifier: GPL-3.0-or-later
// reports/compare/figure_file: the checks of files on opening (truncated PNG and PDF, files
// that are no figures, missing files), and PDF pages rasterised in process.

#include <functional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <QDateTime>
#include <QFile>
#include <QMarginsF>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QTemporaryDir>

#include <qcustomplot.h>

#include "reports/compare/figure_comparison.h"
#include "reports/compare/figure_file.h"
#include "reports/base/figure_export.h"
#include "reports/base/style.h"
#include "tests/reports/compare/compare_test_support.h"

namespace koopinv::reports {
namespace {

using testing::writeFile;
using testing::filled;

QString errorOf(const std::function<void()>& f) { return testing::messageOf<FigureFileError>(f); }

TEST(FigureFile, ATruncatedPngIsNamedAsTruncated) {
  const QTemporaryDir dir;
  const QByteArray png = encodePng(filled(200, 100, Qt::darkCyan));
  const QString whole = dir.filePath(QStringLiteral("whole.png")), cut = dir.filePath(QStringLiteral("cut.png"));
  writeFile(whole, png);
  writeFile(cut, png.left(png.size() - 20));
  EXPECT_EQ(FigureFile(whole).page(0).size(), QSize(200, 100));
  const QString message = errorOf([&] { FigureFile file(cut); });
  EXPECT_TRUE(message.startsWith(cut + QStringLiteral(": truncated PNG: the file ends at byte %1").arg(png.size() - 20)))
      << message.toStdString();
  EXPECT_TRUE(message.contains(QStringLiteral("before the IEND chunk"))) << message.toStdString();
}

TEST(FigureFile, APngDamagedInsideIsNamedByTheChunkWhoseCrcFails) {
  const QTemporaryDir dir;
  const QByteArray png = encodePng(filled(200, 100, Qt::darkCyan));
  const QString whole = dir.filePath(QStringLiteral("whole.png")), damaged = dir.filePath(QStringLiteral("damaged.png"));
  writeFile(whole, png);
  // One bit of the image data flipped (the IDAT chunk follows the signature, IHDR and pHYs).
  const qsizetype idat = png.indexOf("IDAT");
  ASSERT_GT(idat, 0);
  QByteArray bad = png;
  bad[idat + 10] = static_cast<char>(bad[idat + 10] ^ 0x10);
  writeFile(damaged, bad);
  EXPECT_EQ(FigureFile(whole).pixelSize(), QSize(200, 100));
  EXPECT_EQ(errorOf([&] { FigureFile file(damaged); }),
            damaged + QStringLiteral(": not a valid PNG image (the CRC of the IDAT chunk at byte %1 does not match its data: the file "
                                     "is damaged)")
                          .arg(idat - 4));
}

TEST(FigureFile, FilesThatAreNoFiguresAreRefusedWithTheirName) {
  const QTemporaryDir dir;
  const QString text = dir.filePath(QStringLiteral("notes.txt")), fake = dir.filePath(QStringLiteral("fake.png"));
  const QString pdf = dir.filePath(QStringLiteral("cut.pdf")), empty = dir.filePath(QStringLiteral("empty.png"));
  writeFile(text, "hello\n");
  writeFile(fake, "GIF89a....");
  writeFile(pdf, "%PDF-1.4\n1 0 obj\n<<");
  writeFile(empty, "");
  EXPECT_EQ(errorOf([&] { FigureFile f(text); }), text + QStringLiteral(": not a PNG or PDF file (expected a figure: a PNG image or a PDF)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(fake); }), fake + QStringLiteral(": not a PNG image (it does not start with the PNG signature)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(empty); }), empty + QStringLiteral(": not a PNG image (the file is empty)"));
  EXPECT_EQ(errorOf([&] { FigureFile f(pdf); }),
            pdf + QStringLiteral(": truncated PDF: the file (19 bytes) does not end with the %%EOF marker"));
  EXPECT_EQ(errorOf([&] { FigureFile f(dir.filePath(QStringLiteral("none.png"))); }),
            dir.filePath(QStringLiteral("none.png")) + QStringLiteral(": no such file or directory"));
}

/// A one-page PDF of a figure, as koopinv writes them.
QByteArray figurePdf(const QString& path, const std::function<void(QCustomPlot&)>& draw,
                     const QDateTime& date = QDateTime(QDate(2026, 1, 2), QTime(3, 4, 5), Qt::UTC)) {
  QCustomPlot plot;
  plot.resize(style().logicalSize);
  draw(plot);
  savePdf(plot, path, style().logicalSize, QStringLiteral("test"), date);
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly));
  return file.readAll();
}

TEST(FigureFile, PdfPagesAreRasterisedAt100DpiAndDeterministically) {
  const QTemporaryDir dir;
  const auto draw = [](QCustomPlot& plot) {
    plot.addGraph();
    plot.graph(0)->setData({0, 1, 2, 3}, {0, 1, 0, 1});
    plot.xAxis->setRange(0, 3);
    plot.yAxis->setRange(-0.5, 1.5);
  };
  const QString a = dir.filePath(QStringLiteral("a.pdf")), b = dir.filePath(QStringLiteral("b.pdf"));
  figurePdf(a, draw);
  figurePdf(b, [&](QCustomPlot& plot) {
    draw(plot);
    plot.graph(0)->setData({0, 1, 2, 3}, {0, 1, 0.5, 1});
  });
  const FigureFile file(a);
  EXPECT_EQ(file.kind(), FigureKind::pdf);
  ASSERT_EQ(file.pageCount(), 1);
  // 800 x 500 logical pixels at 96 dpi is 600 x 375 pt; at 100 dpi 833 x 521 pixels.
  EXPECT_EQ(file.page(0).size(), QSize(833, 521));
  EXPECT_EQ(comparePixels(file.page(0), FigureFile(a).page(0)).differingPixels, 0);
  const FigureComparison same = compareFigureFiles(a, a, {});
  EXPECT_TRUE(same.pixelsIdentical);
  EXPECT_FALSE(same.differs);
  const FigureComparison changed = compareFigureFiles(a, b, {});
  EXPECT_TRUE(changed.differs);
  ASSERT_EQ(changed.pages.size(), 1u);
  EXPECT_GT(changed.pages[0].pixels.rms, kDefaultTolerance);
  EXPECT_FALSE(changed.pages[0].diffPng.isEmpty());
}

TEST(SameDrawing, AFigureDrawnAgainLaterDrawsTheSamePagesAndNoOtherChangeDoes) {
  const QTemporaryDir dir;
  const auto draw = [](QCustomPlot& plot) {
    plot.addGraph();
    plot.graph(0)->setData({0, 1, 2, 3}, {0, 1, 0, 1});
  };
  const QString a = dir.filePath(QStringLiteral("a.pdf")), b = dir.filePath(QStringLiteral("b.pdf"));
  const QByteArray first = figurePdf(a, draw);
  const QByteArray later = figurePdf(b, draw, QDateTime(QDate(2027, 11, 29), QTime(23, 58, 59), Qt::UTC));
  ASSERT_EQ(first.size(), later.size());
  ASSERT_NE(first, later);  // the creation date
  EXPECT_TRUE(sameDrawing(FigureFile(a), FigureFile(b)));
  EXPECT_EQ(FigureFile(a).page(0), FigureFile(b).page(0));  // what it stands for
  EXPECT_TRUE(sameDrawing(FigureFile(a), FigureFile(a)));

  // Any other change, even of one byte, is not known to draw the same: it is rasterised.
  const auto changed = [&](const QString& name, qsizetype at, char to) {
    QByteArray bytes = later;
    bytes[at] = to;
    const QString path = dir.filePath(name);
    writeFile(path, bytes);
    return sameDrawing(FigureFile(a), FigureFile(path));
  };
  const qsizetype date = later.indexOf("/CreationDate (D:") + 17;
  ASSERT_GT(date, 17);
  EXPECT_FALSE(changed(QStringLiteral("letter.pdf"), date + 3, 'x'));   // a digit of the date to a letter
  const qsizetype length = later.indexOf("/Length ") + 8;
  ASSERT_GT(length, 8);
  EXPECT_FALSE(changed(QStringLiteral("length.pdf"), length, later[length] == '1' ? '2' : '1'));  // a digit elsewhere
  const qsizetype producer = later.indexOf("/Producer (") + 11;
  ASSERT_GT(producer, 11);
  EXPECT_FALSE(changed(QStringLiteral("producer.pdf"), producer + 4, '7'));  // inside the dictionary, not a digit
  QByteArray longer = later;
  longer.insert(date, '1');
  writeFile(dir.filePath(QStringLiteral("longer.pdf")), longer);
  EXPECT_FALSE(sameDrawing(FigureFile(a), FigureFile(dir.filePath(QStringLiteral("longer.pdf")))));

  // PNG files: the same bytes, or not.
  const QString x = dir.filePath(QStringLiteral("x.png")), y = dir.filePath(QStringLiteral("y.png")), z = dir.filePath(QStringLiteral("z.png"));
  writeFile(x, encodePng(filled(20, 10, Qt::darkCyan)));
  writeFile(y, encodePng(filled(20, 10, Qt::darkCyan)));
  writeFile(z, encodePng(filled(20, 10, Qt::darkRed)));
  EXPECT_TRUE(sameDrawing(FigureFile(x), FigureFile(y)));
  EXPECT_FALSE(sameDrawing(FigureFile(x), FigureFile(z)));
  EXPECT_FALSE(sameDrawing(FigureFile(x), FigureFile(a)));
}

TEST(FigureFile, ThePageSizeKnownWithoutDrawingIsTheSizeOfTheDrawnPage) {
  // Pages of sizes in points whose pixels at 100 dpi round up, down and to .5, some turned by
  // /Rotate 90: pageSize must be what Poppler draws, since a page of a PDF that draws the same
  // pages as the other is told by its size alone.
  const QTemporaryDir dir;
  const std::vector<QSizeF> sizes = {{600, 375}, {595.276, 841.89}, {100.3, 50.7}, {333.33, 222.22}, {72.36, 36.18}, {1000.1, 20.02}};
  std::vector<QSize> upright(sizes.size());
  for (const bool rotated : {false, true}) {
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const QString path = dir.filePath(QStringLiteral("page-%1-%2.pdf").arg(i).arg(rotated));
      {
        QPdfWriter writer(path);
        writer.setResolution(72);
        writer.setPageSize(QPageSize(sizes[i], QPageSize::Point));
        writer.setPageMargins(QMarginsF(0, 0, 0, 0));
        QPainter painter(&writer);
        painter.fillRect(QRectF(QPointF(0, 0), sizes[i] / 2), Qt::darkCyan);
      }
      if (rotated) {
        QFile file(path);
        ASSERT_TRUE(file.open(QIODevice::ReadOnly));
        QByteArray bytes = file.readAll();
        file.close();
        // The same length, so that the cross-reference table stays right.
        const qsizetype annots = bytes.indexOf("/Annots ");
        ASSERT_GT(annots, 0);
        const qsizetype end = bytes.indexOf('\n', annots);
        bytes.replace(annots, end - annots, QByteArray("/Rotate 90").leftJustified(end - annots, ' '));
        writeFile(path, bytes);
      }
      const FigureFile figure(path);
      const QSize drawn = figure.page(0).size();
      EXPECT_EQ(figure.pageSize(0), drawn) << sizes[i].width() << " x " << sizes[i].height() << (rotated ? " turned" : "");
      if (rotated) {
        EXPECT_EQ(drawn, upright[i].transposed()) << i;  // the page is turned
      } else {
        upright[i] = drawn;
      }
    }
  }
  const QString png = dir.filePath(QStringLiteral("a.png"));
  writeFile(png, encodePng(filled(31, 17, Qt::darkCyan)));
  EXPECT_EQ(FigureFile(png).pageSize(0), QSize(31, 17));
}

TEST(FigureFile, PagesDrawnFromSeparateDocumentsOnSeveralThreadsAreThePages) {
  const QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("pages.pdf"));
  testing::writePdf(path, {Qt::red, Qt::darkGreen, Qt::blue, Qt::yellow, Qt::black, Qt::cyan});
  const FigureFile file(path);
  std::vector<QImage> pages(static_cast<std::size_t>(file.pageCount()));
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < pages.size(); ++i) threads.emplace_back([&, i] { pages[i] = file.separatePage(static_cast<int>(i)); });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < pages.size(); ++i) EXPECT_EQ(pages[i], file.page(static_cast<int>(i))) << i;
}

}  // namespace
}  // namespace koopinv::reports
