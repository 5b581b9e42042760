// SPDX-License-Identifier: GPL-3.0-or-later
// reports::pinPdfCreationDate: the creation date of a PDF Qt wrote, overwritten in place (the
// same length, so no byte offset moves) with the date a report gives it, whatever zone Qt
// wrote it in; checked on hand-made bytes and on a real Qt PDF read back by pdfinfo. Part of
// koopinv_report_tests, whose main() (test_report.cpp) makes the QApplication.

#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include <QBuffer>
#include <QByteArray>
#include <QDateTime>
#include <QPainter>
#include <QPdfWriter>
#include <QTemporaryDir>

#include "common/files.h"
#include "reports/base/figure_export.h"
#include "reports/base/style.h"
#include "tests/support/poppler.h"

namespace koopinv::reports {
namespace {

TEST(PinPdfCreationDate, OverwritesTheDigitsInPlace) {
  const QByteArray head = QByteArray("%PDF-1.4\n%\xE2\xE3\xCF\xD3\n1 0 obj\n<<\n/Producer (Qt 6.4.2)\n");
  const QByteArray tail("\n/Creator (koopinv)\n>>\nendobj\n2 0 obj 12345678901234 endobj\n%%EOF\n");
  const QByteArray original = head + QByteArray("/CreationDate (D:19990102030405Z)") + tail;
  QByteArray pdf = original;
  pinPdfCreationDate(pdf, QDateTime(QDate(2026, 12, 12), QTime(12, 53, 32, 776), Qt::UTC));
  EXPECT_EQ(pdf.size(), original.size());
  EXPECT_EQ(pdf, head + QByteArray("/CreationDate (D:20261212125332Z)") + tail);  // milliseconds dropped

  // A time given in another zone is written in UTC: 14:00 at +02:00 is 12:00 UTC.
  pdf = original;
  pinPdfCreationDate(pdf, QDateTime(QDate(2026, 6, 1), QTime(14, 0, 0), Qt::OffsetFromUTC, 2 * 3600));
  EXPECT_EQ(pdf, head + QByteArray("/CreationDate (D:20260601120000Z)") + tail);
  // Only the first /CreationDate is the document's: later bytes, even look-alikes, stay.
  QByteArray twice = original + QByteArray("/CreationDate (D:20000101000000Z)");
  const QByteArray expectedTwice = head + QByteArray("/CreationDate (D:20300101000000Z)") + tail + QByteArray("/CreationDate (D:20000101000000Z)");
  pinPdfCreationDate(twice, QDateTime(QDate(2030, 1, 1), QTime(0, 0), Qt::UTC));
  EXPECT_EQ(twice, expectedTwice);
}

TEST(PinPdfCreationDate, ThrowsWithoutACreationDate) {
  QByteArray none("%PDF-1.4\n1 0 obj\n<< /Creator (koopinv) /ModDate (D:20260101000000Z) >>\nendobj\n%%EOF\n");
  const QByteArray before = none;
  const QDateTime when(QDate(2026, 1, 1), QTime(0, 0), Qt::UTC);
  EXPECT_THROW(pinPdfCreationDate(none, when), std::runtime_error);
  EXPECT_EQ(none, before);
  QByteArray empty;
  EXPECT_THROW(pinPdfCreationDate(empty, when), std::runtime_error);
  // Fewer than 14 digits (the field cut short) is not the expected form either.
  QByteArray shortDate("<< /CreationDate (D:2026) >>");
  EXPECT_THROW(pinPdfCreationDate(shortDate, when), std::runtime_error);
  QByteArray cut("<< /CreationDate (D:202601");
  EXPECT_THROW(pinPdfCreationDate(cut, when), std::runtime_error);
}

/// The instant a PDF date string (D:YYYYMMDDHHmmSS followed by Z, +HH'mm' or -HH'mm') names.
QDateTime pdfDate(const QByteArray& pdf) {
  const QByteArray key("/CreationDate (D:");
  const qsizetype at = pdf.indexOf(key);
  if (at < 0) return {};
  const QByteArray text = pdf.mid(at + key.size(), pdf.indexOf(')', at) - at - key.size());
  QDateTime local = QDateTime::fromString(QString::fromLatin1(text.left(14)), QStringLiteral("yyyyMMddHHmmss"));
  if (!local.isValid()) return {};
  int offset = 0;
  if (text.size() > 14 && (text[14] == '+' || text[14] == '-')) {
    offset = (text.mid(15, 2).toInt() * 60 + text.mid(18, 2).toInt()) * 60 * (text[14] == '-' ? -1 : 1);
  }
  local.setOffsetFromUtc(offset);
  return local.toUTC();
}

TEST(PinPdfCreationDate, TheDateIsTrueWhateverZoneQtWroteItIn) {
  // Qt writes the creation date in local time with the zone's offset: Z in UTC, +01'00' in
  // Berlin, +05'30' in India. Pinned, the date must name `created` whatever the offset was,
  // and stay the same length (the xref offsets after it must not move). koopinv sets TZ=UTC
  // itself, but renderReport and pinPdfCreationDate are library functions: in a process on
  // local time they otherwise date the files hours off.
  const QDateTime created(QDate(2026, 12, 12), QTime(12, 53, 32), Qt::UTC);
  for (const char* written : {"D:19990102030405Z", "D:19990102030405+01'00'", "D:19990102030405+05'30'", "D:19990102030405-08'00'"}) {
    SCOPED_TRACE(written);
    const QByteArray original = QByteArray("<< /CreationDate (") + written + QByteArray(") /Creator (koopinv) >>");
    QByteArray pdf = original;
    pinPdfCreationDate(pdf, created);
    EXPECT_EQ(pdf.size(), original.size());
    EXPECT_EQ(pdfDate(pdf), created) << "pinned: " << pdf.toStdString();
    EXPECT_TRUE(pdf.endsWith(") /Creator (koopinv) >>")) << pdf.toStdString();
  }
}

/// A one-page PDF as Qt writes it, in memory.
QByteArray qtPdf() {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  {
    QPdfWriter writer(&buffer);
    writer.setCreator(QStringLiteral("koopinv"));
    QPainter painter(&writer);
    painter.setFont(styleFont(12.0));
    painter.drawText(QPointF(100, 100), QStringLiteral("koopinv"));
  }
  return bytes;
}

TEST(PinPdfCreationDate, DatesARealQtPdf) {
  QByteArray pdf = qtPdf();
  const qsizetype size = pdf.size();
  const QDateTime when(QDate(2031, 7, 8), QTime(9, 10, 11), Qt::UTC);
  pinPdfCreationDate(pdf, when);
  EXPECT_EQ(pdf.size(), size);
  QTemporaryDir dir;
  const QString path = dir.filePath(QStringLiteral("pinned.pdf"));
  writeFileAtomically(path, pdf);
  // pdfInfo fails the test on anything poppler says on stderr: the offsets (xref) are still right.
  const std::map<QString, QString> info = testing::pdfInfo(path);
  EXPECT_EQ(info.at(QStringLiteral("Pages")), QStringLiteral("1"));
  EXPECT_EQ(QDateTime::fromString(info.at(QStringLiteral("CreationDate")), Qt::ISODate).toUTC().toString(Qt::ISODate),
            when.toString(Qt::ISODate));
}

}  // namespace
}  // namespace koopinv::reports
