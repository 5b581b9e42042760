// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// PDF files as a reader sees them, through poppler's tools: pdfinfo's fields, the text of each
/// page (pdftotext) and the pages as images (pdftoppm). Poppler reports a malformed file
/// ("Syntax Error", "Syntax Warning", ...) on stderr and still exits 0: any output on stderr
/// fails the test.

#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QRegularExpression>
#include <QSizeF>
#include <QString>
#include <QStringList>

#include "tests/support/koopinv_process.h"

namespace koopinv::testing {

/// pdfinfo's "Key: value" lines; -isodates gives CreationDate as 2026-12-12T12:53:32Z.
inline std::map<QString, QString> pdfInfo(const QString& pdf, const QStringList& extra = {}) {
  const Outcome info = runProgram(QStringLiteral("pdfinfo"), QStringList{QStringLiteral("-isodates")} + extra + QStringList{pdf},
                                  QFileInfo(pdf).absolutePath());
  EXPECT_EQ(info.exitCode, 0) << pdf.toStdString() << ": " << info.err.toStdString();
  EXPECT_TRUE(info.err.isEmpty()) << pdf.toStdString() << ": " << info.err.toStdString();
  std::map<QString, QString> fields;
  for (const QString& line : QString::fromUtf8(info.out).split(QLatin1Char('\n'))) {
    const qsizetype colon = line.indexOf(QLatin1Char(':'));
    if (colon > 0) fields[line.left(colon).trimmed()] = line.mid(colon + 1).trimmed();
  }
  return fields;
}

/// The page sizes in points, from `pdfinfo -f 1 -l pages`.
inline std::vector<QSizeF> pageSizes(const QString& pdf, int pages) {
  const std::map<QString, QString> info =
      pdfInfo(pdf, {QStringLiteral("-f"), QStringLiteral("1"), QStringLiteral("-l"), QString::number(pages)});
  static const QRegularExpression size(QStringLiteral("^([0-9.]+) x ([0-9.]+) pts"));
  std::vector<QSizeF> sizes;
  for (int p = 1; p <= pages; ++p) {
    const auto it = info.find(QStringLiteral("Page %1 size").arg(p, 4));
    if (it == info.end()) {
      ADD_FAILURE() << "pdfinfo gives no size for page " << p << " of " << pdf.toStdString();
      continue;
    }
    const QRegularExpressionMatch m = size.match(it->second);
    EXPECT_TRUE(m.hasMatch()) << it->second.toStdString();
    sizes.emplace_back(m.captured(1).toDouble(), m.captured(2).toDouble());
  }
  return sizes;
}

/// How pdftotext lays the text out: as it stands on the page (-layout: columns side by side),
/// or in the order it was drawn (-raw: Qt draws a table cell by cell, so a cell wrapped over
/// lines reads as one phrase; pdftotext's default reading order would also join a line ending
/// in "-" to the next, making "--\nmeasured" "-measured").
enum class TextLayout { page, drawn };

/// The text of each page (pdftotext, pages split at form feeds).
inline QStringList pageTexts(const QString& pdf, TextLayout layout = TextLayout::page) {
  const QString mode = layout == TextLayout::page ? QStringLiteral("-layout") : QStringLiteral("-raw");
  const Outcome text = runProgram(QStringLiteral("pdftotext"), {mode, pdf, QStringLiteral("-")}, QFileInfo(pdf).absolutePath());
  EXPECT_EQ(text.exitCode, 0) << text.err.toStdString();
  EXPECT_TRUE(text.err.isEmpty()) << pdf.toStdString() << ": " << text.err.toStdString();
  // Qt shapes "ff", "fi", "fl", "ffi" and "ffl" into ligature glyphs, which pdftotext gives back
  // as U+FB00 to U+FB04.
  QString all = QString::fromUtf8(text.out);
  const char* const ligatures[] = {"ff", "fi", "fl", "ffi", "ffl"};
  for (int k = 0; k < 5; ++k) all.replace(QChar(0xFB00 + k), QLatin1String(ligatures[k]));
  QStringList pages = all.split(QLatin1Char('\f'));
  if (!pages.isEmpty() && pages.back().trimmed().isEmpty()) pages.removeLast();
  return pages;
}

/// The pages of `pdf` rasterised by pdftoppm at `dpi` into `scratch` (and removed from there).
inline std::vector<QImage> rasterise(const QString& pdf, int dpi, const QString& scratch) {
  const QString prefix = QDir(scratch).filePath(QFileInfo(pdf).completeBaseName());
  const Outcome run =
      runProgram(QStringLiteral("pdftoppm"), {QStringLiteral("-r"), QString::number(dpi), QStringLiteral("-png"), pdf, prefix}, scratch);
  EXPECT_EQ(run.exitCode, 0) << pdf.toStdString() << ": " << run.err.toStdString();
  EXPECT_TRUE(run.err.isEmpty()) << "pdftoppm " << pdf.toStdString() << " reports: " << run.err.toStdString();
  // prefix-1.png, or prefix-01.png, ... (zero-padded to the page count's width).
  const QString base = QFileInfo(prefix).fileName() + QLatin1Char('-');
  std::map<int, QString> byPage;
  for (const QString& name : QDir(scratch).entryList(QDir::Files, QDir::Name)) {
    if (!name.startsWith(base) || !name.endsWith(QStringLiteral(".png"))) continue;
    bool ok = false;
    const int page = name.mid(base.size()).chopped(4).toInt(&ok);
    if (ok) byPage[page] = QDir(scratch).filePath(name);
  }
  std::vector<QImage> images;
  for (const auto& [page, path] : byPage) {
    QImage image(path);
    EXPECT_FALSE(image.isNull()) << path.toStdString();
    images.push_back(image.convertToFormat(QImage::Format_RGB32));
    QFile::remove(path);
  }
  return images;
}

}  // namespace koopinv::testing
