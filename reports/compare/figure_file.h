// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_file.h
/// A figure file to compare, PNG or PDF, checked on opening, and its pages as images.
///
/// PDF. Pages are rasterised in process by Poppler (Splash backend) at kPdfDpi on white paper,
/// with graphics and text antialiasing on, text hinting off, no thin-line enhancement.

#include <memory>
#include <stdexcept>

#include <QByteArray>
#include <QImage>
#include <QSize>
#include <QSizeF>
#include <QString>

namespace Poppler {
class Document;
}

namespace koopinv::reports {

/// Rasterisation resolution of PDF pages (a koopinv figure page, 600 x 375 pt, gives 833 x 521
/// pixels).
inline constexpr double kPdfDpi = 100.0;

/// A file that cannot be compared: missing, unreadable, not a PNG or PDF, truncated. what() is
/// "<path>: <what is wrong>". Bad input (exit code 2).
class FigureFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FigureKind { png, pdf };

/// "PNG" or "PDF".
QString figureKindName(FigureKind kind);

/// A PNG or PDF figure file, checked on opening: a PNG's chunks must reach IEND with their
/// CRCs right, a PDF must end with %%EOF and Poppler must load it. Pages are decoded or
/// rasterised one at a time (one a thread, with separatePage), so a long PDF is never held as
/// images all at once. Throws FigureFileError.
class FigureFile {
 public:
  explicit FigureFile(const QString& path);
  ~FigureFile();
  FigureFile(FigureFile&&) noexcept;
  FigureFile& operator=(FigureFile&&) noexcept;

  const QString& path() const { return path_; }
  FigureKind kind() const { return kind_; }
  const QByteArray& bytes() const { return bytes_; }
  int pageCount() const;
  /// The size in pixels of a PNG, from its header (not decoded); invalid for a PDF.
  QSize pixelSize() const { return pixelSize_; }
  /// Page `index` (0-based) as an image: the PNG itself, or the PDF page rasterised at kPdfDpi.
  QImage page(int index) const;
  /// The same image, drawn from a Poppler document of its own: the pages of one file may be
  /// rasterised on several threads at once (a Poppler document serves one thread at a time).
  QImage separatePage(int index) const;
  /// The size in points of PDF page `index` as it is drawn (its crop box, turned by its
  /// /Rotate); invalid for a PNG or a page Poppler cannot find. Pages of one size in points are
  /// rasterised to images of one size in pixels.
  QSizeF pagePoints(int index) const;
  /// The size in pixels of page `index` as page() makes it, without drawing it: the PNG's
  /// size, or the PDF page's size in points at kPdfDpi, rounded as Poppler rounds it.
  QSize pageSize(int index) const;
  /// PDF page `index` rasterised at `dpi` rather than kPdfDpi (a thumbnail), from a document
  /// of its own when `separate` (as separatePage). Throws FigureFileError.
  QImage pdfPageAt(int index, double dpi, bool separate) const;

 private:
  QImage pageOf(Poppler::Document* pdf, int index, double dpi = kPdfDpi) const;

  QString path_;
  FigureKind kind_ = FigureKind::png;
  QByteArray bytes_;
  QSize pixelSize_;
  std::unique_ptr<Poppler::Document> pdf_;
};

/// Whether two figure files draw the same pages, so that one's images stand for the other's:
/// the same bytes, or two PDFs of one length whose bytes differ only in digits inside the
/// strings of the document information dictionary (the object the trailer's /Info names, with
/// no keys but Title, Author, Subject, Keywords, Creator, Producer, CreationDate, ModDate and
/// Trapped), which no page draws. Qt writes /CreationDate from the clock: a report drawn twice
/// differs there alone.
bool sameDrawing(const FigureFile& a, const FigureFile& b);

/// The kind of the figure at `path` by its content (and its name, when it ends in .png or
/// .pdf, which must agree). Throws FigureFileError.
FigureKind figureKindOf(const QString& path);

}  // namespace koopinv::reports
