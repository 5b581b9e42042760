// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/figure_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include <QBuffer>
#include <QColor>
#include <QCryptographicHash>
#include <QFile>
#include <QFileInfo>
#include <QImageReader>
#include <QJsonArray>
#include <QJsonDocument>
#include <QLocale>
#include <QVariant>
#include <QtEndian>

#include <poppler-qt6.h>

namespace koopinv::reports {
namespace {

[[noreturn]] void fail(const QString& path, const QString& reason) {
  throw FigureFileError((path + QStringLiteral(": ") + reason).toStdString());
}

/// The shortest text that reads back to the same double.
QString shortest(double value) { return QString::number(value, 'g', QLocale::FloatingPointShortest); }

/// Opens `file` (at `path`) for reading; a missing file, a directory or one that cannot be read
/// is an error naming it.
void openForReading(const QString& path, QFile& file) {
  const QFileInfo info(path);
  if (!info.exists()) fail(path, QStringLiteral("no such file or directory"));
  if (info.isDir()) fail(path, QStringLiteral("is a directory, expected a file"));
  if (!file.open(QIODevice::ReadOnly)) fail(path, QStringLiteral("cannot be read (%1)").arg(file.errorString()));
}

QByteArray readWhole(const QString& path) {
  QFile file(path);
  openForReading(path, file);
  return file.readAll();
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

QString compactJson(const QJsonValue& value) {
  if (value.isUndefined()) return QStringLiteral("(absent)");
  QString text;
  if (value.isObject()) {
    text = QString::fromUtf8(QJsonDocument(value.toObject()).toJson(QJsonDocument::Compact));
  } else if (value.isArray()) {
    text = QString::fromUtf8(QJsonDocument(value.toArray()).toJson(QJsonDocument::Compact));
  } else {
    // A scalar: wrap it in an array and strip the brackets.
    text = QString::fromUtf8(QJsonDocument(QJsonArray{value}).toJson(QJsonDocument::Compact)).mid(1);
    text.chop(1);
  }
  constexpr qsizetype kLongest = 100;
  if (text.size() > kLongest) text = text.left(kLongest - 3) + QStringLiteral("...");
  return text;
}

/// A sidecar's series, decoded.
struct Series {
  QString name;
  QByteArray bytes;
  std::vector<double> values;
};

std::vector<Series> decodeSeries(const QString& path, const QJsonObject& sidecar) {
  const QJsonValue list = sidecar.value(QStringLiteral("series"));
  if (!list.isArray()) fail(path, QStringLiteral("not a koopinv figure sidecar (expected a \"series\" array)"));
  std::vector<Series> series;
  std::map<QString, int> seen;
  const QJsonArray array = list.toArray();
  for (qsizetype i = 0; i < array.size(); ++i) {
    const QString field = QStringLiteral("series[%1]").arg(i);
    const QJsonObject s = array[i].toObject();
    if (!array[i].isObject()) fail(path, field + QStringLiteral(": expected an object"));
    if (!s.value(QStringLiteral("name")).isString()) fail(path, field + QStringLiteral(".name: expected a string"));
    const QJsonValue count = s.value(QStringLiteral("count"));
    const double n = count.toDouble(-1.0);
    if (!count.isDouble() || n < 0 || n != std::floor(n) || n > 1e12)
      fail(path, field + QStringLiteral(".count: expected a non-negative integer"));
    const QJsonValue encoded = s.value(QStringLiteral("float64_le_base64"));
    if (!encoded.isString()) fail(path, field + QStringLiteral(".float64_le_base64: expected a base64 string"));
    const QByteArray::FromBase64Result decoded =
        QByteArray::fromBase64Encoding(encoded.toString().toLatin1(), QByteArray::AbortOnBase64DecodingErrors);
    if (!decoded) fail(path, field + QStringLiteral(".float64_le_base64: not valid base64"));
    const qint64 expected = 8 * static_cast<qint64>(n);
    if (decoded.decoded.size() != expected)
      fail(path, field + QStringLiteral(".float64_le_base64: holds %1 bytes, expected 8 x count = %2")
                             .arg(decoded.decoded.size())
                             .arg(expected));
    const QJsonValue hash = s.value(QStringLiteral("sha256"));
    if (hash.isString() &&
        hash.toString() != QString::fromLatin1(QCryptographicHash::hash(*decoded, QCryptographicHash::Sha256).toHex()))
      fail(path, field + QStringLiteral(".sha256: does not match the values of float64_le_base64 (was the sidecar edited?)"));
    Series out;
    out.name = s.value(QStringLiteral("name")).toString();
    // Two series of one name are told apart by their order.
    if (const int k = ++seen[out.name]; k > 1) out.name += QStringLiteral(" (%1)").arg(k);
    out.bytes = *decoded;
    out.values.resize(static_cast<std::size_t>(n));
    for (std::size_t j = 0; j < out.values.size(); ++j) {
      const std::uint64_t bits = qFromLittleEndian<std::uint64_t>(out.bytes.constData() + 8 * j);
      std::memcpy(&out.values[j], &bits, 8);
    }
    series.push_back(std::move(out));
  }
  return series;
}

/// |a - b| with NaN against NaN equal and NaN against a number infinitely far.
double distance(double a, double b) {
  if (a == b) return 0.0;
  const bool na = std::isnan(a), nb = std::isnan(b);
  if (na && nb) return 0.0;
  if (na || nb) return std::numeric_limits<double>::infinity();
  return std::abs(a - b);
}

/// The time series plotted with `name` ("<label>: t" beside "<label>: y"), if any.
const Series* timeOf(const std::vector<Series>& series, const QString& name) {
  const qsizetype colon = name.lastIndexOf(QStringLiteral(": "));
  const QString t = colon < 0 ? QStringLiteral("t") : name.left(colon) + QStringLiteral(": t");
  if (t == name) return nullptr;
  for (const Series& s : series)
    if (s.name == t) return &s;
  return nullptr;
}

QImage rgba(const QImage& image) { return image.convertToFormat(QImage::Format_RGBA8888); }

bool opaque(const QImage& image) {
  if (!image.hasAlphaChannel()) return true;
  for (int y = 0; y < image.height(); ++y) {
    const uchar* row = image.constScanLine(y);
    for (int x = 0; x < image.width(); ++x)
      if (row[4 * x + 3] != 255) return false;
  }
  return true;
}

QString sizeText(QSize size) { return QStringLiteral("%1 x %2").arg(size.width()).arg(size.height()); }

/// The RMS as text, precise enough to read it against the tolerance it was compared with.
QString rmsText(double rms, double tolerance) {
  const QString text = QString::number(rms, 'g', 4);
  return (rms > tolerance) != (text.toDouble() > tolerance) ? shortest(rms) : text;
}

}  // namespace

QString figureKindName(FigureKind kind) { return kind == FigureKind::png ? QStringLiteral("PNG") : QStringLiteral("PDF"); }

QString dataVerdictName(DataVerdict verdict) {
  switch (verdict) {
    case DataVerdict::identical: return QStringLiteral("identical");
    case DataVerdict::withinTolerance: return QStringLiteral("within tolerance");
    case DataVerdict::differs: return QStringLiteral("differs");
  }
  return QString();
}

FigureKind figureKindOf(const QString& path) {
  QFile file(path);
  openForReading(path, file);
  return kindOfBytes(path, file.read(8));
}

FigureFile::FigureFile(const QString& path) : path_(path), bytes_(readWhole(path)) {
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

PixelComparison comparePixels(const QImage& reference, const QImage& candidate) {
  PixelComparison result;
  result.referenceSize = reference.size();
  result.newSize = candidate.size();
  result.sameSize = reference.size() == candidate.size();
  if (!result.sameSize) return result;
  const QImage a = rgba(reference), b = rgba(candidate);
  const int channels = opaque(a) && opaque(b) ? 3 : 4;
  std::uint64_t squares = 0;
  int left = a.width(), top = a.height(), right = -1, bottom = -1;
  for (int y = 0; y < a.height(); ++y) {
    const uchar* p = a.constScanLine(y);
    const uchar* q = b.constScanLine(y);
    for (int x = 0; x < a.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < channels; ++c) {
        const int d = std::abs(int(p[4 * x + c]) - int(q[4 * x + c]));
        squares += static_cast<std::uint64_t>(d * d);
        largest = std::max(largest, d);
      }
      if (largest == 0) continue;
      ++result.differingPixels;
      result.maxDifference = std::max(result.maxDifference, largest);
      left = std::min(left, x);
      right = std::max(right, x);
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  }
  const double values = static_cast<double>(a.width()) * a.height() * channels;
  result.rms = values > 0 ? std::sqrt(static_cast<double>(squares) / values) : 0.0;
  const double pixels = static_cast<double>(a.width()) * a.height();
  result.differingFraction = pixels > 0 ? static_cast<double>(result.differingPixels) / pixels : 0.0;
  if (result.differingPixels > 0) result.changedRegion = QRect(QPoint(left, top), QPoint(right, bottom));
  return result;
}

QImage differenceImage(const QImage& reference, const QImage& candidate) {
  if (reference.size() != candidate.size()) throw std::invalid_argument("differenceImage: the images differ in size");
  const QImage a = rgba(reference), b = rgba(candidate);
  QImage diff(b.size(), QImage::Format_RGB32);
  const PixelComparison pixels = comparePixels(a, b);
  // The region that changed, framed a few pixels outside so the frame hides no change.
  // Its width follows the image's, so that it stays visible when a page shows the image small.
  const int width = std::max(3, b.width() / 200), margin = 2 * width;
  const QRect frame = pixels.changedRegion.isEmpty() ? QRect() : pixels.changedRegion.adjusted(-margin, -margin, margin, margin);
  const QRect inner = frame.adjusted(width, width, -width, -width);
  for (int y = 0; y < b.height(); ++y) {
    const uchar* p = a.constScanLine(y);
    const uchar* q = b.constScanLine(y);
    auto* out = reinterpret_cast<QRgb*>(diff.scanLine(y));
    for (int x = 0; x < b.width(); ++x) {
      int largest = 0;
      for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(int(p[4 * x + c]) - int(q[4 * x + c])));
      if (largest >= kStrongDifference) {
        out[x] = kDiffStrong;
      } else if (largest > 0) {
        out[x] = kDiffWeak;
      } else if (frame.contains(x, y) && !inner.contains(x, y)) {
        out[x] = kDiffFrame;
      } else {
        // Grey, faded towards white: the figure stays readable behind the changes.
        const int grey = qGray(q[4 * x], q[4 * x + 1], q[4 * x + 2]);
        const int faded = 255 - (255 - grey) * 3 / 10;
        out[x] = qRgb(faded, faded, faded);
      }
    }
  }
  return diff;
}

QJsonObject readSidecar(const QString& path) {
  const QByteArray bytes = readWhole(path);
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  if (error.error != QJsonParseError::NoError)
    fail(path, QStringLiteral("not a JSON document (%1 at byte %2)").arg(error.errorString()).arg(error.offset));
  if (!document.isObject()) fail(path, QStringLiteral("not a koopinv figure sidecar (expected a JSON object)"));
  decodeSeries(path, document.object());
  return document.object();
}

DataComparison compareSidecars(const QJsonObject& reference, const QJsonObject& candidate, double dataTolerance) {
  DataComparison result;
  result.dataTolerance = dataTolerance;
  const std::vector<Series> a = decodeSeries(QStringLiteral("reference sidecar"), reference);
  const std::vector<Series> b = decodeSeries(QStringLiteral("new sidecar"), candidate);
  std::map<QString, const Series*> byName;
  for (const Series& s : b) byName[s.name] = &s;
  bool identical = true, comparable = true;
  std::set<QString> inReference;
  for (const Series& s : a) {
    inReference.insert(s.name);
    const auto found = byName.find(s.name);
    SeriesDifference d;
    d.name = s.name;
    d.referenceCount = static_cast<qint64>(s.values.size());
    if (found == byName.end()) {
      d.change = SeriesDifference::Change::removed;
      result.differences.push_back(d);
      identical = comparable = false;
      continue;
    }
    const Series& t = *found->second;
    ++result.seriesCompared;
    d.newCount = static_cast<qint64>(t.values.size());
    if (s.values.size() != t.values.size()) {
      d.change = SeriesDifference::Change::count;
      result.differences.push_back(d);
      identical = comparable = false;
      continue;
    }
    if (s.bytes == t.bytes) continue;
    identical = false;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double gap = distance(s.values[i], t.values[i]);
      if (gap == 0.0) continue;
      ++d.differingValues;
      if (d.index < 0 || gap > d.maxAbsDifference) {
        d.maxAbsDifference = gap;
        d.index = static_cast<qint64>(i);
        d.referenceValue = s.values[i];
        d.newValue = t.values[i];
      }
    }
    result.maxAbsDifference = std::max(result.maxAbsDifference, d.maxAbsDifference);
    if (d.maxAbsDifference > dataTolerance) {
      if (const Series* time = timeOf(b, s.name); time && time->values.size() == t.values.size())
        d.t = time->values[static_cast<std::size_t>(d.index)];
      result.differences.push_back(d);
    }
  }
  for (const Series& s : b) {
    if (inReference.count(s.name)) continue;
    SeriesDifference d;
    d.name = s.name;
    d.change = SeriesDifference::Change::added;
    d.newCount = static_cast<qint64>(s.values.size());
    result.differences.push_back(d);
    identical = comparable = false;
  }
  if (identical) {
    result.verdict = DataVerdict::identical;
  } else if (comparable && result.differences.empty()) {
    result.verdict = DataVerdict::withinTolerance;
  } else {
    result.verdict = DataVerdict::differs;
  }

  // The rest of the sidecar: who drew the figure, with what, from which runs.
  QStringList fields = reference.keys();
  for (const QString& key : candidate.keys())
    if (!reference.contains(key)) fields << key;
  fields.sort();
  // The fields that explain a change of pixels come first.
  const QStringList first{QStringLiteral("runs"), QStringLiteral("renderer"), QStringLiteral("font"),
                          QStringLiteral("qt_version"), QStringLiteral("qcustomplot_version"),
                          QStringLiteral("rasteriser"), QStringLiteral("png_size")};
  std::stable_sort(fields.begin(), fields.end(), [&](const QString& x, const QString& y) {
    const auto rank = [&](const QString& f) { const qsizetype i = first.indexOf(f); return i < 0 ? first.size() : i; };
    return rank(x) < rank(y);
  });
  for (const QString& field : fields) {
    if (field == QStringLiteral("series")) continue;
    const QJsonValue x = reference.value(field), y = candidate.value(field);
    if (x == y) continue;
    result.notes.push_back({field, compactJson(x), compactJson(y)});
  }
  return result;
}

QString sidecarPath(const QString& figurePath) {
  const QString suffix = QFileInfo(figurePath).suffix();
  return suffix.isEmpty() ? figurePath + QStringLiteral(".json")
                          : figurePath.left(figurePath.size() - suffix.size()) + QStringLiteral("json");
}

QByteArray pngBytes(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw std::runtime_error("cannot encode a PNG image");
  return bytes;
}

namespace {

constexpr int kThumbnailWidth = 480;

QByteArray thumbnail(const QImage& image) {
  return pngBytes(image.width() > kThumbnailWidth ? image.scaledToWidth(kThumbnailWidth, Qt::SmoothTransformation) : image);
}

}  // namespace

FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options) {
  const FigureFile a(reference);
  const FigureFile b(candidate);
  if (a.kind() != b.kind())
    throw FigureFileError(QStringLiteral("%1 and %2: expected two figures of one kind, got a %3 and a %4")
                              .arg(reference, candidate, figureKindName(a.kind()), figureKindName(b.kind()))
                              .toStdString());
  FigureComparison result;
  result.reference = reference;
  result.candidate = candidate;
  result.kind = a.kind();
  result.tolerance = options.tolerance;
  result.referencePages = a.pageCount();
  result.newPages = b.pageCount();
  result.pixelsIdentical = result.referencePages == result.newPages;
  result.pixelsWithinTolerance = result.referencePages == result.newPages;
  if (result.referencePages != result.newPages)
    result.problems << QStringLiteral("%1 pages -> %2 pages").arg(result.referencePages).arg(result.newPages);
  const bool paged = a.kind() == FigureKind::pdf && std::max(result.referencePages, result.newPages) > 1;
  for (int i = 0; i < std::min(result.referencePages, result.newPages); ++i) {
    const QImage x = a.page(i), y = b.page(i);
    PageComparison page;
    page.page = i + 1;
    page.pixels = comparePixels(x, y);
    page.withinTolerance = page.pixels.sameSize && page.pixels.rms <= options.tolerance;
    const QString where = paged ? QStringLiteral("page %1: ").arg(page.page) : QString();
    if (!page.pixels.sameSize) {
      result.problems << where + QStringLiteral("size %1 -> %2").arg(sizeText(page.pixels.referenceSize), sizeText(page.pixels.newSize));
    } else if (!page.withinTolerance) {
      result.problems << where + QStringLiteral("RMS %1 > %2").arg(rmsText(page.pixels.rms, options.tolerance), shortest(options.tolerance));
    }
    const bool identical = page.pixels.sameSize && page.pixels.differingPixels == 0;
    if (page.pixels.sameSize && !identical) page.diffPng = pngBytes(differenceImage(x, y));
    if (options.keepImages) {
      if (identical) {
        page.images.thumbnail = thumbnail(y);
      } else {
        page.images.reference = a.kind() == FigureKind::png ? a.bytes() : pngBytes(x);
        page.images.candidate = b.kind() == FigureKind::png ? b.bytes() : pngBytes(y);
        page.images.diff = page.diffPng;
      }
    }
    result.pixelsIdentical = result.pixelsIdentical && identical;
    result.pixelsWithinTolerance = result.pixelsWithinTolerance && page.withinTolerance;
    result.pages.push_back(std::move(page));
  }

  const QString sideA = sidecarPath(reference), sideB = sidecarPath(candidate);
  const bool hasA = QFileInfo(sideA).isFile(), hasB = QFileInfo(sideB).isFile();
  if (hasA) result.referenceSidecar = sideA;
  if (hasB) result.newSidecar = sideB;
  if (hasA && hasB) {
    result.data = compareSidecars(readSidecar(sideA), readSidecar(sideB), options.dataTolerance);
    if (result.data->verdict == DataVerdict::differs) result.problems << QStringLiteral("data differs");
  } else if (hasA) {
    readSidecar(sideA);
    result.problems << QStringLiteral("no sidecar beside the new figure (the reference has %1)").arg(sideA);
  } else if (hasB) {
    readSidecar(sideB);
    result.problems << QStringLiteral("no sidecar beside the reference (the new figure has %1)").arg(sideB);
  }
  result.differs = !result.problems.isEmpty();
  return result;
}

QStringList describeComparison(const FigureComparison& c) {
  QStringList lines;
  const auto pixelLine = [&](const PageComparison& page) {
    const PixelComparison& p = page.pixels;
    if (!p.sameSize)
      return QStringLiteral("size %1 -> %2: not compared pixel by pixel").arg(sizeText(p.referenceSize), sizeText(p.newSize));
    if (p.differingPixels == 0) return QStringLiteral("pixels identical (%1)").arg(sizeText(p.newSize));
    const QRect& r = p.changedRegion;
    return QStringLiteral("RMS %1 %2 %3; max channel difference %4 of 255; %5 pixels differ (%6%), in x %7-%8, y %9-%10")
        .arg(rmsText(p.rms, c.tolerance), page.withinTolerance ? QStringLiteral("<=") : QStringLiteral(">"), shortest(c.tolerance))
        .arg(p.maxDifference)
        .arg(p.differingPixels)
        .arg(QString::number(100.0 * p.differingFraction, 'g', 3))
        .arg(r.left())
        .arg(r.right())
        .arg(r.top())
        .arg(r.bottom());
  };
  if (c.referencePages != c.newPages)
    lines << QStringLiteral("%1 pages -> %2 pages; the first %3 compared").arg(c.referencePages).arg(c.newPages).arg(c.pages.size());
  const bool paged = c.kind == FigureKind::pdf && std::max(c.referencePages, c.newPages) > 1;
  if (!paged) {
    for (const PageComparison& page : c.pages) lines << pixelLine(page);
  } else {
    int identical = 0;
    for (const PageComparison& page : c.pages) {
      if (page.pixels.sameSize && page.pixels.differingPixels == 0) {
        ++identical;
      } else {
        lines << QStringLiteral("page %1: ").arg(page.page) + pixelLine(page);
      }
    }
    if (identical > 0)
      lines << (identical == static_cast<int>(c.pages.size()) ? QStringLiteral("all %1 pages pixel-identical").arg(identical)
                                                                : QStringLiteral("%1 other pages pixel-identical").arg(identical));
  }

  if (!c.data) {
    if (!c.referenceSidecar.isEmpty())
      lines << QStringLiteral("data not compared: no sidecar beside the new figure (the reference has %1)").arg(c.referenceSidecar);
    else if (!c.newSidecar.isEmpty())
      lines << QStringLiteral("data not compared: no sidecar beside the reference (the new figure has %1)").arg(c.newSidecar);
    else
      lines << QStringLiteral("data not compared: neither figure has a sidecar");
    return lines;
  }
  const DataComparison& d = *c.data;
  switch (d.verdict) {
    case DataVerdict::identical:
      lines << QStringLiteral("data identical (%1 series, every hash equal)").arg(d.seriesCompared);
      break;
    case DataVerdict::withinTolerance:
      lines << QStringLiteral("data within tolerance (%1 series, max |a - b| = %2 <= %3)")
                   .arg(d.seriesCompared)
                   .arg(shortest(d.maxAbsDifference), shortest(d.dataTolerance));
      break;
    case DataVerdict::differs:
      lines << QStringLiteral("data differs (%1 series compared, data tolerance %2):").arg(d.seriesCompared).arg(shortest(d.dataTolerance));
      break;
  }
  for (const SeriesDifference& s : d.differences) {
    switch (s.change) {
      case SeriesDifference::Change::values:
        lines << QStringLiteral("  \"%1\": max |a - b| = %2 at index %3%4: %5 -> %6; %7 of %8 values differ")
                     .arg(s.name, shortest(s.maxAbsDifference))
                     .arg(s.index)
                     .arg(s.t ? QStringLiteral(" (t = %1)").arg(shortest(*s.t)) : QString())
                     .arg(shortest(s.referenceValue), shortest(s.newValue))
                     .arg(s.differingValues)
                     .arg(s.newCount);
        break;
      case SeriesDifference::Change::count:
        lines << QStringLiteral("  \"%1\": %2 values -> %3 values").arg(s.name).arg(s.referenceCount).arg(s.newCount);
        break;
      case SeriesDifference::Change::added:
        lines << QStringLiteral("  \"%1\": added (%2 values)").arg(s.name).arg(s.newCount);
        break;
      case SeriesDifference::Change::removed:
        lines << QStringLiteral("  \"%1\": removed (it had %2 values)").arg(s.name).arg(s.referenceCount);
        break;
    }
  }
  if (d.verdict != DataVerdict::differs && !c.pixelsIdentical) {
    lines << (d.notes.empty()
                  ? QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (the sidecars name the "
                                   "same software: another machine's fonts or FreeType?)")
                  : QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (see the notes)"));
  }
  for (const SidecarNote& n : d.notes) lines << QStringLiteral("note: %1: %2 -> %3").arg(n.field, n.reference, n.candidate);
  return lines;
}

QString statusName(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return QStringLiteral("differs");
    case SummaryEntry::Status::withinTolerance: return QStringLiteral("within tolerance");
    case SummaryEntry::Status::identical: return QStringLiteral("identical");
    case SummaryEntry::Status::missingInNew: return QStringLiteral("missing in NEW");
    case SummaryEntry::Status::extraInNew: return QStringLiteral("extra in NEW");
  }
  return QString();
}

namespace {


QString statusClass(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return QStringLiteral("differs");
    case SummaryEntry::Status::withinTolerance: return QStringLiteral("within");
    case SummaryEntry::Status::identical: return QStringLiteral("identical");
    case SummaryEntry::Status::missingInNew:
    case SummaryEntry::Status::extraInNew: return QStringLiteral("missing");
  }
  return QString();
}

QString escaped(const QString& text) { return text.toHtmlEscaped(); }

QString dataUri(const QByteArray& png) {
  return QStringLiteral("data:image/png;base64,") + QString::fromLatin1(png.toBase64());
}

QString imageFigure(const QString& caption, const QByteArray& png, const QString& alt) {
  if (png.isEmpty())
    return QStringLiteral("<figure><figcaption>%1</figcaption><div class=\"noimage\">no image</div></figure>").arg(caption);
  return QStringLiteral("<figure><figcaption>%1</figcaption><img src=\"%2\" alt=\"%3\"></figure>")
      .arg(caption, dataUri(png), escaped(alt));
}

const char* const kStyle = R"css(
:root { --differs: #c62828; --within: #b26a00; --identical: #2e7d32; --missing: #6a1b9a; }
* { box-sizing: border-box; }
body { margin: 0; background: #eef0f3; color: #1d232a; font: 14px/1.45 "DejaVu Sans", Verdana, Arial, sans-serif; }
header { background: #1f2933; color: #fff; padding: 16px 28px 14px; }
header h1 { margin: 0 0 6px; font-size: 22px; }
header p { margin: 3px 0; }
header code { background: rgba(255,255,255,0.14); padding: 1px 6px; border-radius: 3px; }
.overall { font-size: 17px; font-weight: bold; margin-top: 8px; }
.overall.differs { color: #ff8a80; } .overall.ok { color: #a5d6a7; }
.legend { font-size: 12.5px; color: #cfd8dc; }
.swatch { display: inline-block; width: 12px; height: 12px; vertical-align: -1px; margin: 0 4px 0 10px; border: 1px solid #fff; }
main { padding: 14px 28px 28px; }
h2 { font-size: 17px; margin: 22px 0 8px; }
table.toc { border-collapse: collapse; width: 100%; background: #fff; font-size: 13px; box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
table.toc th { text-align: left; background: #f6f7f9; font-weight: bold; }
table.toc th, table.toc td { padding: 4px 10px; border-bottom: 1px solid #e4e6ea; }
table.toc td.number { text-align: right; font-variant-numeric: tabular-nums; }
a { color: #0051e0; text-decoration: none; } a:hover { text-decoration: underline; }
.badge { display: inline-block; padding: 1px 9px; border-radius: 10px; color: #fff; font-size: 12px; font-weight: bold; white-space: nowrap; }
.badge.differs { background: var(--differs); } .badge.within { background: var(--within); }
.badge.identical { background: var(--identical); } .badge.missing { background: var(--missing); }
section.pair { background: #fff; margin: 16px 0; padding: 10px 16px 16px; border-left: 6px solid #999; box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
section.pair.differs { border-left-color: var(--differs); } section.pair.within { border-left-color: var(--within); }
section.pair.missing { border-left-color: var(--missing); } section.pair.identical { border-left-color: var(--identical); }
section.pair h3 { margin: 4px 0 6px; font-size: 16px; word-break: break-all; }
section.pair h3 .badge { margin-right: 8px; vertical-align: 2px; }
section.pair h4 { margin: 12px 0 4px; font-size: 14px; }
.paths { font-size: 12px; color: #5f6b76; word-break: break-all; margin: 0 0 6px; }
ul.lines { list-style: none; margin: 6px 0 10px; padding: 8px 10px; background: #f6f7f9; border-radius: 4px;
           font: 12.5px/1.5 "DejaVu Sans Mono", Menlo, Consolas, monospace; white-space: pre-wrap; word-break: break-word; }
ul.lines li.problem { color: var(--differs); font-weight: bold; }
.images { display: grid; grid-template-columns: repeat(3, minmax(0, 1fr)); gap: 12px; }
.images.one { grid-template-columns: minmax(0, 1fr) minmax(0, 2fr); }
figure { margin: 0; }
figcaption { font-size: 12px; color: #5f6b76; margin-bottom: 3px; }
figure img { display: block; width: 100%; height: auto; border: 1px solid #c9ced4; background: #fff; }
.noimage { border: 1px dashed #c9ced4; color: #8a949e; padding: 30px; text-align: center; font-size: 12px; }
input.zoom { display: none; }
label.zoomlabel { display: inline-block; margin: 0 0 6px; font-size: 12px; color: #0051e0; cursor: pointer; user-select: none; }
input.zoom:checked ~ .images { grid-template-columns: minmax(0, 1fr); }
.thumbs { display: grid; grid-template-columns: repeat(auto-fill, minmax(150px, 1fr)); gap: 8px; margin-top: 8px; }
.gallery { display: grid; grid-template-columns: repeat(auto-fill, minmax(300px, 1fr)); gap: 12px; align-items: start; }
.card { background: #fff; padding: 8px 10px 10px; border-top: 4px solid var(--identical); box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
.card h3 { font-size: 13px; margin: 2px 0 4px; word-break: break-all; }
.card p { font-size: 12px; color: #5f6b76; margin: 0 0 6px; }
ul.files { background: #fff; margin: 0; padding: 8px 12px 8px 30px; font: 12.5px/1.6 "DejaVu Sans Mono", Menlo, Consolas, monospace; }
)css";

/// The largest RMS over the pages compared, as text for the table of contents.
QString rmsCell(const FigureComparison& c) {
  double rms = 0.0;
  for (const PageComparison& page : c.pages) {
    if (!page.pixels.sameSize) return QStringLiteral("size changed");
    rms = std::max(rms, page.pixels.rms);
  }
  return c.pages.empty() ? QStringLiteral("-") : rmsText(rms, c.tolerance);
}

QString pixelsCell(const FigureComparison& c) {
  qint64 differing = 0, all = 0;
  for (const PageComparison& page : c.pages) {
    differing += page.pixels.differingPixels;
    all += static_cast<qint64>(page.pixels.newSize.width()) * page.pixels.newSize.height();
  }
  if (all == 0) return QStringLiteral("-");
  return differing == 0 ? QStringLiteral("0") : QStringLiteral("%1%").arg(QString::number(100.0 * differing / all, 'g', 3));
}

QString dataCell(const FigureComparison& c) {
  if (c.data) return dataVerdictName(c.data->verdict);
  return c.referenceSidecar.isEmpty() && c.newSidecar.isEmpty() ? QStringLiteral("no sidecars") : QStringLiteral("sidecar missing");
}

QString linesList(const QStringList& lines, const QStringList& problems) {
  QString html = QStringLiteral("<ul class=\"lines\">");
  if (!problems.isEmpty())
    html += QStringLiteral("<li class=\"problem\">%1</li>").arg(escaped(QStringLiteral("differs: ") + problems.join(QStringLiteral("; "))));
  for (const QString& line : lines) html += QStringLiteral("<li>%1</li>").arg(escaped(line));
  return html + QStringLiteral("</ul>");
}

QString pairSection(const SummaryEntry& entry, int number) {
  const QString cls = statusClass(entry.status);
  QString html = QStringLiteral("<section class=\"pair %1\" id=\"figure-%2\"><h3><span class=\"badge %1\">%3</span>%4</h3>")
                     .arg(cls)
                     .arg(number)
                     .arg(escaped(statusName(entry.status)), escaped(entry.path));
  if (!entry.comparison) {
    const bool missing = entry.status == SummaryEntry::Status::missingInNew;
    html += QStringLiteral("<p class=\"paths\">only in %1: %2</p>")
                .arg(missing ? QStringLiteral("REF") : QStringLiteral("NEW"), escaped(entry.onlySidePath));
    html += linesList({}, {missing ? QStringLiteral("the reference has this figure, NEW does not")
                                   : QStringLiteral("NEW has this figure, the reference does not")});
    for (std::size_t i = 0; i < entry.onlySide.size(); ++i) {
      const QString caption = (missing ? QStringLiteral("reference") : QStringLiteral("new")) +
                              (entry.onlySide.size() > 1 ? QStringLiteral(", page %1").arg(i + 1) : QString());
      html += QStringLiteral("<div class=\"images one\">%1</div>").arg(imageFigure(caption, entry.onlySide[i], entry.path));
    }
    return html + QStringLiteral("</section>\n");
  }
  const FigureComparison& c = *entry.comparison;
  html += QStringLiteral("<p class=\"paths\">reference %1<br>new %2</p>").arg(escaped(c.reference), escaped(c.candidate));
  html += linesList(describeComparison(c), c.problems);
  const bool paged = c.pages.size() > 1;
  QString thumbs;
  for (const PageComparison& page : c.pages) {
    const QString suffix = paged ? QStringLiteral(", page %1").arg(page.page) : QString();
    if (!page.images.thumbnail.isEmpty()) {
      thumbs += imageFigure(QStringLiteral("page %1: identical").arg(page.page), page.images.thumbnail, entry.path + suffix);
      continue;
    }
    const QString id = QStringLiteral("zoom-%1-%2").arg(number).arg(page.page);
    if (paged)
      html += QStringLiteral("<h4>page %1 %2</h4>")
                  .arg(page.page)
                  .arg(page.withinTolerance ? QStringLiteral("(within tolerance)") : QStringLiteral("(differs)"));
    // The checkbox switches its own page between side by side and one image per row (CSS only).
    html += QStringLiteral("<div class=\"page\"><input type=\"checkbox\" class=\"zoom\" id=\"%1\"><label class=\"zoomlabel\" "
                           "for=\"%1\">one image per row / side by side</label>")
                .arg(id);
    html += QStringLiteral("<div class=\"images\">%1%2%3</div></div>")
                .arg(imageFigure(QStringLiteral("reference") + suffix, page.images.reference, QStringLiteral("reference ") + entry.path + suffix),
                     imageFigure(QStringLiteral("new") + suffix, page.images.candidate, QStringLiteral("new ") + entry.path + suffix),
                     page.pixels.sameSize ? imageFigure(QStringLiteral("difference (on the new image)") + suffix, page.images.diff,
                                                        QStringLiteral("difference ") + entry.path + suffix)
                                          : QStringLiteral("<figure><figcaption>difference</figcaption><div class=\"noimage\">"
                                                           "the sizes differ: no pixel comparison</div></figure>"));
  }
  if (!thumbs.isEmpty()) html += QStringLiteral("<div class=\"thumbs\">%1</div>").arg(thumbs);
  return html + QStringLiteral("</section>\n");
}

QString identicalCard(const SummaryEntry& entry, int number) {
  const FigureComparison& c = *entry.comparison;
  QString html = QStringLiteral("<div class=\"card\" id=\"figure-%1\"><h3>%2</h3><p>%3</p>")
                     .arg(number)
                     .arg(escaped(entry.path), escaped(describeComparison(c).join(QStringLiteral("; "))));
  if (!c.pages.empty() && !c.pages.front().images.thumbnail.isEmpty())
    html += QStringLiteral("<img src=\"%1\" alt=\"%2\" style=\"width:100%;border:1px solid #c9ced4\">")
                .arg(dataUri(c.pages.front().images.thumbnail), escaped(entry.path));
  return html + QStringLiteral("</div>\n");
}

QString fileList(const QString& title, const QStringList& files) {
  if (files.isEmpty()) return QString();
  QString html = QStringLiteral("<h2>%1 (%2)</h2><ul class=\"files\">").arg(escaped(title)).arg(files.size());
  for (const QString& f : files) html += QStringLiteral("<li>%1</li>").arg(escaped(f));
  return html + QStringLiteral("</ul>\n");
}

QString colour(QRgb rgb) { return QColor(rgb).name(); }

}  // namespace

QByteArray summaryHtml(const ComparisonSummary& summary) {
  std::map<SummaryEntry::Status, int> counts;
  for (const SummaryEntry& e : summary.entries) ++counts[e.status];
  const int differing = counts[SummaryEntry::Status::differs] + counts[SummaryEntry::Status::missingInNew] +
                        counts[SummaryEntry::Status::extraInNew];
  const bool differs = differing > 0 || !summary.missingFiles.isEmpty() || !summary.extraFiles.isEmpty();
  QStringList parts;
  parts << QStringLiteral("%1 of %2 figures differ").arg(counts[SummaryEntry::Status::differs]).arg(summary.entries.size());
  if (counts[SummaryEntry::Status::missingInNew]) parts << QStringLiteral("%1 missing in NEW").arg(counts[SummaryEntry::Status::missingInNew]);
  if (counts[SummaryEntry::Status::extraInNew]) parts << QStringLiteral("%1 extra in NEW").arg(counts[SummaryEntry::Status::extraInNew]);
  parts << QStringLiteral("%1 within tolerance").arg(counts[SummaryEntry::Status::withinTolerance]);
  parts << QStringLiteral("%1 identical").arg(counts[SummaryEntry::Status::identical]);

  QString html = QStringLiteral("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                                "<meta name=\"generator\" content=\"koopinv compare\">"
                                "<title>koopinv compare: %1 against %2</title><style>%3</style></head><body>\n")
                     .arg(escaped(summary.candidate), escaped(summary.reference), QString::fromLatin1(kStyle));
  html += QStringLiteral("<header><h1>koopinv compare</h1><p>reference <code>%1</code> &nbsp; new <code>%2</code></p>"
                         "<p>pixel tolerance: RMS &le; %3 (0-255, all channels) &nbsp; data tolerance: max |a - b| &le; %4</p>"
                         "<p class=\"overall %5\">%6</p>"
                         "<p class=\"legend\">difference images: the new figure in grey;"
                         "<span class=\"swatch\" style=\"background:%7\"></span>a channel changed by %8 or more of 255"
                         "<span class=\"swatch\" style=\"background:%9\"></span>less (edges, antialiasing)"
                         "<span class=\"swatch\" style=\"background:%10\"></span>frame around the changed region</p></header>\n<main>\n")
              .arg(escaped(summary.reference), escaped(summary.candidate), shortest(summary.tolerance), shortest(summary.dataTolerance),
                   differs ? QStringLiteral("differs") : QStringLiteral("ok"),
                   escaped(parts.join(QStringLiteral(" \u00b7 ")) + (differs ? QString() : QStringLiteral(": no differences"))),
                   colour(kDiffStrong), QString::number(kStrongDifference), colour(kDiffWeak), colour(kDiffFrame));

  html += QStringLiteral("<h2>Figures (%1)</h2><table class=\"toc\"><tr><th>figure</th><th>verdict</th><th>RMS</th>"
                         "<th>pixels differing</th><th>data</th></tr>\n")
              .arg(summary.entries.size());
  for (std::size_t i = 0; i < summary.entries.size(); ++i) {
    const SummaryEntry& e = summary.entries[i];
    const bool both = e.comparison.has_value();
    html += QStringLiteral("<tr><td><a href=\"#figure-%1\">%2</a></td><td><span class=\"badge %3\">%4</span></td>"
                           "<td class=\"number\">%5</td><td class=\"number\">%6</td><td>%7</td></tr>\n")
                .arg(i + 1)
                .arg(escaped(e.path), statusClass(e.status), escaped(statusName(e.status)),
                     both ? rmsCell(*e.comparison) : QStringLiteral("-"), both ? pixelsCell(*e.comparison) : QStringLiteral("-"),
                     both ? escaped(dataCell(*e.comparison)) : QStringLiteral("-"));
  }
  html += QStringLiteral("</table>\n");

  QString sections, gallery;
  for (std::size_t i = 0; i < summary.entries.size(); ++i) {
    const SummaryEntry& e = summary.entries[i];
    if (e.status == SummaryEntry::Status::identical && e.comparison && !e.comparison->differs) {
      gallery += identicalCard(e, static_cast<int>(i + 1));
    } else {
      sections += pairSection(e, static_cast<int>(i + 1));
    }
  }
  if (!sections.isEmpty()) html += QStringLiteral("<h2>To review</h2>\n") + sections;
  if (!gallery.isEmpty()) html += QStringLiteral("<h2>Identical</h2><div class=\"gallery\">\n") + gallery + QStringLiteral("</div>\n");
  html += fileList(QStringLiteral("Missing in NEW"), summary.missingFiles);
  html += fileList(QStringLiteral("Extra in NEW"), summary.extraFiles);
  html += fileList(QStringLiteral("Ignored (not .png, .pdf or a figure's .json sidecar)"), summary.ignoredFiles);
  html += QStringLiteral("</main></body></html>\n");
  return html.toUtf8();
}

}  // namespace koopinv::reports
