// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/figure_file.h"

#include <cctype>
#include <cstring>
#include <mutex>
#include <utility>

#include <QBuffer>
#include <QFileInfo>
#include <QImageReader>
#include <QStringList>
#include <QVariant>
#include <QtEndian>

#include <poppler-qt6.h>
#include <zlib.h>

#include "common/errors.h"
#include "common/files.h"

namespace koopinv::reports {
namespace {

[[noreturn]] void fail(const QString& path, const QString& reason) {
  throw FigureFileError((path + QStringLiteral(": ") + reason).toStdString());
}

/// The bytes of the figure at `path`; a missing file, a directory or one that cannot be read is
/// an error naming it.
QByteArray readFigure(const QString& path) {
  try {
    return readNamedFile(path);
  } catch (const InputError& error) {
    fail(path, error.reason());
  }
}

const QByteArray kPngSignature("\x89PNG\r\n\x1a\n", 8);

bool hasSuffix(const QString& path, const char* suffix) {
  return QFileInfo(path).suffix().compare(QLatin1String(suffix), Qt::CaseInsensitive) == 0;
}

FigureKind kindOfBytes(const QString& path, const QByteArray& bytes) {
  const bool png = bytes.startsWith(kPngSignature);
  const bool pdf = bytes.startsWith("%PDF-");
  if (hasSuffix(path, "png") && !png)
    fail(path, bytes.isEmpty() ? QStringLiteral("not a PNG image (the file is empty)")
                               : QStringLiteral("not a PNG image (it does not start with the PNG signature)"));
  if (hasSuffix(path, "pdf") && !pdf)
    fail(path, bytes.isEmpty() ? QStringLiteral("not a PDF file (the file is empty)")
                               : QStringLiteral("not a PDF file (it does not start with %PDF-)"));
  if (png) return FigureKind::png;
  if (pdf) return FigureKind::pdf;
  fail(path, QStringLiteral("not a PNG or PDF file (expected a figure: a PNG image or a PDF)"));
}

/// A PNG's chunks, from the signature to IEND, must lie inside the file: a file cut short
/// (a partial download, a full disk) is named as truncated, not decoded in part. Each chunk's
/// CRC must match its type and data, as a PNG decoder requires, so that a file damaged inside
/// is told even when it is not decoded (two files of the same bytes, figure_comparison.h).
/// Returns the image's size from the IHDR chunk.
QSize checkPngStructure(const QString& path, const QByteArray& bytes) {
  qsizetype at = kPngSignature.size();
  QByteArray last;
  QSize size;
  for (;;) {
    if (at + 8 > bytes.size())
      fail(path, QStringLiteral("truncated PNG: the file ends at byte %1, %2, before the IEND chunk")
                     .arg(bytes.size())
                     .arg(last.isEmpty() ? QStringLiteral("right after the signature")
                                         : QStringLiteral("after the %1 chunk").arg(QString::fromLatin1(last))));
    const quint32 length = qFromBigEndian<quint32>(bytes.constData() + at);
    const QByteArray type = bytes.mid(at + 4, 4);
    if (last.isEmpty() && type != "IHDR") fail(path, QStringLiteral("not a valid PNG image (the first chunk is not IHDR)"));
    if (length > 0x7fffffffu) fail(path, QStringLiteral("not a valid PNG image (a chunk length of %1)").arg(length));
    const qsizetype end = at + 12 + static_cast<qsizetype>(length);
    if (end > bytes.size())
      fail(path, QStringLiteral("truncated PNG: the file ends at byte %1, inside the %2 chunk (which would end at byte %3), before "
                                "the IEND chunk")
                     .arg(bytes.size())
                     .arg(QString::fromLatin1(type))
                     .arg(end));
    const auto* typeAndData = reinterpret_cast<const Bytef*>(bytes.constData() + at + 4);
    const quint32 crc = static_cast<quint32>(crc32(crc32(0L, Z_NULL, 0), typeAndData, static_cast<uInt>(length) + 4));
    if (crc != qFromBigEndian<quint32>(bytes.constData() + end - 4))
      fail(path, QStringLiteral("not a valid PNG image (the CRC of the %1 chunk at byte %2 does not match its data: the file is "
                                "damaged)")
                     .arg(QString::fromLatin1(type))
                     .arg(at));
    if (type == "IHDR") {
      if (length != 13) fail(path, QStringLiteral("not a valid PNG image (an IHDR chunk of %1 bytes, expected 13)").arg(length));
      const quint32 width = qFromBigEndian<quint32>(bytes.constData() + at + 8);
      const quint32 height = qFromBigEndian<quint32>(bytes.constData() + at + 12);
      if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu)
        fail(path, QStringLiteral("not a valid PNG image (a size of %1 x %2 pixels)").arg(width).arg(height));
      size = QSize(static_cast<int>(width), static_cast<int>(height));
    }
    if (type == "IEND") return size;
    last = type;
    at = end;
  }
}

/// Poppler's messages, collected while a document loads or a page is drawn: Poppler reports
/// them on the thread that meets them, so each thread has its own.
QStringList& popplerMessages() {
  thread_local QStringList messages;
  return messages;
}

void collectPopplerMessage(const QString& message, const QVariant&) { popplerMessages() << message.trimmed(); }

/// Poppler's message function is one for the process: set once, before any document loads.
void collectPopplerMessages() {
  static std::once_flag once;
  std::call_once(once, [] { Poppler::setDebugErrorFunction(&collectPopplerMessage, QVariant()); });
}

/// Loads a PDF from `bytes` for rasterising as figure_file.h says (null when Poppler cannot).
std::unique_ptr<Poppler::Document> loadedPdf(const QByteArray& bytes) {
  collectPopplerMessages();
  std::unique_ptr<Poppler::Document> pdf = Poppler::Document::loadFromData(bytes);
  if (!pdf || pdf->isLocked()) return pdf;
  pdf->setRenderBackend(Poppler::Document::SplashBackend);
  pdf->setPaperColor(Qt::white);
  pdf->setRenderHint(Poppler::Document::Antialiasing, true);
  pdf->setRenderHint(Poppler::Document::TextAntialiasing, true);
  pdf->setRenderHint(Poppler::Document::TextHinting, false);
  pdf->setRenderHint(Poppler::Document::TextSlightHinting, false);
  pdf->setRenderHint(Poppler::Document::ThinLineSolid, false);
  pdf->setRenderHint(Poppler::Document::ThinLineShape, false);
  pdf->setRenderHint(Poppler::Document::OverprintPreview, false);
  pdf->setRenderHint(Poppler::Document::IgnorePaperColor, false);
  return pdf;
}

QString popplerDetail() {
  QStringList messages = popplerMessages();
  messages.removeDuplicates();
  if (messages.isEmpty()) return QString();
  if (messages.size() > 3) messages = messages.mid(0, 3) << QStringLiteral("...");
  return QStringLiteral(" (") + messages.join(QStringLiteral("; ")) + QLatin1Char(')');
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

bool isPdfSpace(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\0'; }

/// Reads an unsigned decimal number at `at` (after PDF white space), moving past it.
bool readNumber(const QByteArray& pdf, qsizetype& at, qint64& number) {
  while (at < pdf.size() && isPdfSpace(pdf[at])) ++at;
  const qsizetype start = at;
  number = 0;
  while (at < pdf.size() && isDigit(pdf[at]) && at - start < 12) number = 10 * number + (pdf[at++] - '0');
  return at > start && at - start < 12;
}

/// Whether the bytes at `at` (after PDF white space) are `word`, moving past it.
bool readWord(const QByteArray& pdf, qsizetype& at, const char* word) {
  while (at < pdf.size() && isPdfSpace(pdf[at])) ++at;
  const qsizetype length = static_cast<qsizetype>(std::strlen(word));
  if (pdf.mid(at, length) != word) return false;
  at += length;
  return true;
}

/// The bytes [first, last) of the object the trailer's /Info names, in a PDF with one classic
/// cross-reference table as Qt writes it; {0, 0} when there is none such.
std::pair<qsizetype, qsizetype> infoObject(const QByteArray& pdf) {
  const qsizetype startxref = pdf.lastIndexOf("startxref");
  if (startxref < 0) return {};
  qsizetype at = startxref + 9;
  qint64 xref = 0;
  if (!readNumber(pdf, at, xref) || xref >= startxref) return {};
  at = xref;
  if (!readWord(pdf, at, "xref")) return {};
  const qsizetype trailer = pdf.indexOf("trailer", at);
  if (trailer < 0 || trailer > startxref) return {};
  qsizetype info = pdf.indexOf("/Info", trailer);
  if (info < 0 || info > startxref || pdf.indexOf("/Prev", trailer) >= 0) return {};
  info += 5;
  qint64 number = 0, generation = 0;
  if (!readNumber(pdf, info, number) || !readNumber(pdf, info, generation) || !readWord(pdf, info, "R")) return {};
  // The table: subsections "first count", each followed by count entries of 20 bytes.
  qint64 offset = -1;
  for (;;) {
    qint64 first = 0, count = 0;
    if (!readNumber(pdf, at, first) || !readNumber(pdf, at, count)) return {};
    while (at < pdf.size() && isPdfSpace(pdf[at])) ++at;
    if (at + 20 * count > trailer) return {};
    if (number >= first && number < first + count) {
      qsizetype entry = at + 20 * (number - first);
      const qsizetype entryStart = entry;
      qint64 entryGeneration = 0;
      if (!readNumber(pdf, entry, offset) || entry != entryStart + 10 || !readNumber(pdf, entry, entryGeneration) ||
          entryGeneration != generation || !readWord(pdf, entry, "n"))
        return {};
      break;
    }
    at += 20 * count;
    while (at < pdf.size() && isPdfSpace(pdf[at])) ++at;
    if (at >= trailer) return {};
  }
  if (offset < 0 || offset >= xref) return {};
  qsizetype object = offset;
  qint64 objectNumber = 0, objectGeneration = 0;
  if (!readNumber(pdf, object, objectNumber) || objectNumber != number || !readNumber(pdf, object, objectGeneration) ||
      objectGeneration != generation || !readWord(pdf, object, "obj"))
    return {};
  const qsizetype end = pdf.indexOf("endobj", object);
  if (end < 0 || end > xref) return {};
  return {object, end};
}

/// Whether the information dictionary [first, last) of `a` and `b` (equal elsewhere) differ
/// only in digits inside literal strings, and name no keys but the standard ones.
bool onlyInformationDiffers(const QByteArray& a, const QByteArray& b, qsizetype first, qsizetype last) {
  static const QList<QByteArray> names{"Title",   "Author",       "Subject", "Keywords", "Creator", "Producer",
                                       "CreationDate", "ModDate", "Trapped", "True",     "False",   "Unknown"};
  int depth = 0;  // of parentheses: inside a literal string when > 0
  for (qsizetype i = first; i < last; ++i) {
    const char c = a[i];
    if (c != b[i] && !(depth > 0 && isDigit(c) && isDigit(b[i]))) return false;
    if (depth > 0) {
      if (c == '\\') {
        ++i;
        if (i < last && a[i] != b[i] && !(isDigit(a[i]) && isDigit(b[i]))) return false;
      } else if (c == '(') {
        ++depth;
      } else if (c == ')') {
        --depth;
      }
      continue;
    }
    if (c == '(') {
      depth = 1;
    } else if (c == '/') {
      qsizetype end = i + 1;
      while (end < last && (std::isalnum(static_cast<unsigned char>(a[end])))) ++end;
      if (!names.contains(a.mid(i + 1, end - i - 1))) return false;
      i = end - 1;
    } else if (c == '<') {
      if (i + 1 == last || a[i + 1] != '<') return false;  // a hexadecimal string: not read here
      ++i;
    } else if (c == '%' || c == '[' || c == '{') {
      return false;
    }
  }
  // One dictionary, no nested ones, and nothing that a reader recovering a damaged file could
  // take for an object.
  const QByteArray object = a.mid(first, last - first);
  return depth == 0 && object.count("<<") == 1 && !object.contains("obj");
}

}  // namespace

bool sameDrawing(const FigureFile& a, const FigureFile& b) {
  if (a.kind() != b.kind()) return false;
  const QByteArray& x = a.bytes();
  const QByteArray& y = b.bytes();
  if (x == y) return true;
  if (a.kind() != FigureKind::pdf || x.size() != y.size()) return false;
  const std::pair<qsizetype, qsizetype> info = infoObject(x);
  if (info.second <= info.first || infoObject(y) != info) return false;
  const auto [first, last] = info;
  return std::memcmp(x.constData(), y.constData(), static_cast<std::size_t>(first)) == 0 &&
         std::memcmp(x.constData() + last, y.constData() + last, static_cast<std::size_t>(x.size() - last)) == 0 &&
         onlyInformationDiffers(x, y, first, last);
}

QString figureKindName(FigureKind kind) { return kind == FigureKind::png ? QStringLiteral("PNG") : QStringLiteral("PDF"); }

FigureKind figureKindOf(const QString& path) { return kindOfBytes(path, readFigure(path)); }

FigureFile::FigureFile(const QString& path) : path_(path), bytes_(readFigure(path)) {
  kind_ = kindOfBytes(path, bytes_);
  if (kind_ == FigureKind::png) {
    pixelSize_ = checkPngStructure(path, bytes_);
    return;
  }
  // Qt and every other writer end a PDF with %%EOF (and a line end): a file cut short does not.
  QByteArray tail = bytes_.right(1024);
  while (!tail.isEmpty() && (tail.endsWith('\n') || tail.endsWith('\r') || tail.endsWith(' ') || tail.endsWith('\0'))) tail.chop(1);
  if (!tail.endsWith("%%EOF"))
    fail(path, QStringLiteral("truncated PDF: the file (%1 bytes) does not end with the %%EOF marker").arg(bytes_.size()));
  popplerMessages().clear();
  pdf_ = loadedPdf(bytes_);
  if (!pdf_) fail(path, QStringLiteral("not a readable PDF%1").arg(popplerDetail()));
  if (pdf_->isLocked()) fail(path, QStringLiteral("an encrypted PDF: it cannot be rasterised without its password"));
  if (pdf_->numPages() < 1) fail(path, QStringLiteral("a PDF without pages"));
}

FigureFile::~FigureFile() = default;
FigureFile::FigureFile(FigureFile&&) noexcept = default;
FigureFile& FigureFile::operator=(FigureFile&&) noexcept = default;

int FigureFile::pageCount() const { return pdf_ ? pdf_->numPages() : 1; }

QImage FigureFile::page(int index) const { return pageOf(pdf_.get(), index); }

QImage FigureFile::separatePage(int index) const { return kind_ == FigureKind::png ? pageOf(nullptr, index) : pdfPageAt(index, kPdfDpi, true); }

QImage FigureFile::pdfPageAt(int index, double dpi, bool separate) const {
  if (!separate) return pageOf(pdf_.get(), index, dpi);
  popplerMessages().clear();
  const std::unique_ptr<Poppler::Document> own = loadedPdf(bytes_);
  if (!own || own->isLocked())
    fail(path_, QStringLiteral("page %1 could not be rasterised%2").arg(index + 1).arg(popplerDetail()));
  return pageOf(own.get(), index, dpi);
}

QSize FigureFile::pageSize(int index) const {
  if (kind_ == FigureKind::png) return pixelSize_;
  // Poppler's Splash output is (int)(points * dpi / 72 + 0.5) pixels a side (SplashOutputDev::
  // startPage); tests/reports/compare/test_figure_file.cpp checks it against drawn pages.
  const QSizeF points = pagePoints(index);
  if (!points.isValid()) return QSize();
  const auto pixels = [](double length) { return static_cast<int>(length * kPdfDpi / 72.0 + 0.5); };
  return QSize(pixels(points.width()), pixels(points.height()));
}

QSizeF FigureFile::pagePoints(int index) const {
  if (!pdf_) return QSizeF();
  const std::unique_ptr<Poppler::Page> page = pdf_->page(index);
  return page ? page->pageSizeF() : QSizeF();
}

QImage FigureFile::pageOf(Poppler::Document* pdf, int index, double dpi) const {
  if (kind_ == FigureKind::png) {
    QBuffer buffer;
    buffer.setData(bytes_);
    buffer.open(QIODevice::ReadOnly);
    QImageReader reader(&buffer, "png");
    const QImage image = reader.read();
    if (image.isNull()) fail(path_, QStringLiteral("not a readable PNG image (%1)").arg(reader.errorString()));
    return image;
  }
  popplerMessages().clear();
  const std::unique_ptr<Poppler::Page> page = pdf->page(index);
  const QImage image = page ? page->renderToImage(dpi, dpi) : QImage();
  if (image.isNull()) fail(path_, QStringLiteral("page %1 could not be rasterised%2").arg(index + 1).arg(popplerDetail()));
  return image;
}

}  // namespace koopinv::reports
