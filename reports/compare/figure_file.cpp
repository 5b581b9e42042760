// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/figure_file.h"

#include <QBuffer>
#include <QFileInfo>
#include <QImageReader>
#include <QStringList>
#include <QVariant>
#include <QtEndian>

#include <poppler-qt6.h>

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
/// (a partial download, a full disk) is named as truncated, not decoded in part.
void checkPngStructure(const QString& path, const QByteArray& bytes) {
  qsizetype at = kPngSignature.size();
  QByteArray last;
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
    if (type == "IEND") return;
    last = type;
    at = end;
  }
}

/// Poppler's messages, collected while a document loads.
QStringList& popplerMessages() {
  static QStringList messages;
  return messages;
}

void collectPopplerMessage(const QString& message, const QVariant&) { popplerMessages() << message.trimmed(); }

QString popplerDetail() {
  QStringList messages = popplerMessages();
  messages.removeDuplicates();
  if (messages.isEmpty()) return QString();
  if (messages.size() > 3) messages = messages.mid(0, 3) << QStringLiteral("...");
  return QStringLiteral(" (") + messages.join(QStringLiteral("; ")) + QLatin1Char(')');
}

}  // namespace

QString figureKindName(FigureKind kind) { return kind == FigureKind::png ? QStringLiteral("PNG") : QStringLiteral("PDF"); }

FigureKind figureKindOf(const QString& path) { return kindOfBytes(path, readFigure(path)); }

FigureFile::FigureFile(const QString& path) : path_(path), bytes_(readFigure(path)) {
  kind_ = kindOfBytes(path, bytes_);
  if (kind_ == FigureKind::png) {
    checkPngStructure(path, bytes_);
    return;
  }
  // Qt and every other writer end a PDF with %%EOF (and a line end): a file cut short does not.
  QByteArray tail = bytes_.right(1024);
  while (!tail.isEmpty() && (tail.endsWith('\n') || tail.endsWith('\r') || tail.endsWith(' ') || tail.endsWith('\0'))) tail.chop(1);
  if (!tail.endsWith("%%EOF"))
    fail(path, QStringLiteral("truncated PDF: the file (%1 bytes) does not end with the %%EOF marker").arg(bytes_.size()));
  popplerMessages().clear();
  Poppler::setDebugErrorFunction(&collectPopplerMessage, QVariant());
  pdf_ = Poppler::Document::loadFromData(bytes_);
  if (!pdf_) fail(path, QStringLiteral("not a readable PDF%1").arg(popplerDetail()));
  if (pdf_->isLocked()) fail(path, QStringLiteral("an encrypted PDF: it cannot be rasterised without its password"));
  if (pdf_->numPages() < 1) fail(path, QStringLiteral("a PDF without pages"));
  pdf_->setRenderBackend(Poppler::Document::SplashBackend);
  pdf_->setPaperColor(Qt::white);
  pdf_->setRenderHint(Poppler::Document::Antialiasing, true);
  pdf_->setRenderHint(Poppler::Document::TextAntialiasing, true);
  pdf_->setRenderHint(Poppler::Document::TextHinting, false);
  pdf_->setRenderHint(Poppler::Document::TextSlightHinting, false);
  pdf_->setRenderHint(Poppler::Document::ThinLineSolid, false);
  pdf_->setRenderHint(Poppler::Document::ThinLineShape, false);
  pdf_->setRenderHint(Poppler::Document::OverprintPreview, false);
  pdf_->setRenderHint(Poppler::Document::IgnorePaperColor, false);
}

FigureFile::~FigureFile() = default;
FigureFile::FigureFile(FigureFile&&) noexcept = default;
FigureFile& FigureFile::operator=(FigureFile&&) noexcept = default;

int FigureFile::pageCount() const { return pdf_ ? pdf_->numPages() : 1; }

QImage FigureFile::page(int index) const {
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
  const std::unique_ptr<Poppler::Page> page = pdf_->page(index);
  const QImage image = page ? page->renderToImage(kPdfDpi, kPdfDpi) : QImage();
  if (image.isNull()) fail(path_, QStringLiteral("page %1 could not be rasterised%2").arg(index + 1).arg(popplerDetail()));
  return image;
}

QByteArray pngBytes(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw std::runtime_error("cannot encode a PNG image");
  return bytes;
}

}  // namespace koopinv::reports
