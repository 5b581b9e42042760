// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_compare.h
/// Figure regression: a figure file against its reference, by its pixels and, when both have a
/// sidecar (<stem>.json, written by renderReport), by the data it plots. The data check tells
/// "the numbers changed" apart from "only the rasterisation changed" (a new font, FreeType, Qt or
/// QCustomPlot, another machine).
///
/// Pixels. Both images are read as 8-bit RGBA, not premultiplied. With n = W x H pixels, C
/// channels and a_pc, b_pc the 0-255 values of channel c of pixel p in the reference and in the
/// new image:
///
///     RMS = sqrt( (1 / (n C)) sum_p sum_c (a_pc - b_pc)^2 )
///
/// C = 3 (R, G, B) when both images are fully opaque, as every koopinv figure is, else C = 4
/// (R, G, B, A). This is matplotlib's calculate_rms (matplotlib.testing.compare, which
/// pytest-mpl uses): the root mean square over every channel value of the images, with alpha
/// dropped from opaque images. A pair is within tolerance when RMS <= tolerance. Beside it:
/// the maximum channel difference max |a_pc - b_pc| (0-255), the differing pixels (any channel
/// differs) and their fraction of n, and the bounding box of the differing pixels. Images of
/// different sizes are not compared: a difference, with no RMS.
///
/// PDF. Pages are rasterised in process by Poppler (Splash backend) at kPdfDpi on white paper,
/// with graphics and text antialiasing on, text hinting off, no thin-line enhancement; page k of
/// the reference is compared with page k of the new file. A different page count is a
/// difference; the common pages are still compared.
///
/// Data. The sidecars' series are matched by name. "identical": the same names, and every
/// series' count and sha256 equal. "within tolerance": the same names and counts, and
/// max |a_i - b_i| <= the data tolerance for every series (default 0: exact; a NaN against a
/// number is an infinite difference, NaN against NaN none). Otherwise "differs", with, for each
/// differing series, its largest |a_i - b_i|, the index i where it is (and the time, when the
/// figure plots a series "<label>: t" of the same length), both values and how many values
/// differ; series added and removed; a changed count. The other fields of the sidecar (runs,
/// renderer, font, qt_version, qcustomplot_version, rasteriser, png_size, caption, ...) are
/// compared too and reported as notes: they explain a pixel change without a data change, and
/// are not differences by themselves.

#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <QByteArray>
#include <QImage>
#include <QJsonObject>
#include <QRect>
#include <QSize>
#include <QString>
#include <QStringList>

namespace Poppler {
class Document;
}

namespace koopinv::reports {

/// The default RMS tolerance of `koopinv compare`, on 0-255 values as defined above.
///
/// Calibrated on koopinv's own figures, drawn as savePng draws them (1600 x 1000; Qt 6.4.2,
/// QCustomPlot 2.1.0, DejaVu Sans 2.37) from a real run of paper-disturbed; the test
/// Calibration.* in tests/compare/test_figure_compare.cpp measures and prints these numbers:
///
/// | the same data drawn differently                                  | RMS   |
/// |---|---|
/// | Figure 1 moved by 0.05 / 0.1 / 0.25 pixel (layout drift)          | 2.00 / 2.47 / 4.60 |
/// | antialiasing of the window shading off / zero line on / legend on | 0.62 / 1.97 / 2.66 |
/// | antialiasing of the grid on                                       | 3.54  |
/// | text antialiasing off (fontconfig, through `koopinv report`)      | 8.4 - 10.5 |
/// | antialiasing of the curves off / of everything off / on           | 11.8 / 14.6 / 16.7 |
/// | Figure 2, the diagnostics: antialiasing of everything off         | 20.1, 19.7 |
///
/// | a real change                                                    | RMS   |
/// |---|---|
/// | diagnostics: one entry of K / one singular value moved 1 pixel    | 0.39 / 0.69 |
/// | Figure 1: "run 2" -> "run 3" in the title                         | 1.59  |
/// | diagnostics: every entry of K one pixel taller                    | 5.18  |
/// | Figure 1: the curve y_d moved up by one pixel                     | 5.24  |
/// | Figure 2: the curve C x - y_d moved by one pixel                  | 6.83  |
/// | Figure 1 translated by one whole pixel                            | 16.0  |
///
/// koopinv's figures are dense in thin antialiased lines and text (the measured y of Figure 1
/// is 10001 noisy points), so a change of the rasteriser moves many pixels a little:
/// switching antialiasing for the curves or for everything (11.8 - 20) changes more than moving
/// a curve by a whole pixel (5.2). No tolerance passes the one and catches the other; that is
/// the data check's job. The default, 3, sits between drift by a tenth of a pixel (2.47, the
/// largest "noise" kept below it) and a curve or all bars moved by one pixel (5.18, the
/// smallest whole-pixel move): 0.5 above the one, 2.2 below the other, and a little looser than
/// pytest-mpl's 2. Antialiasing switched for a large class of elements fails the pixel check
/// on purpose; the data verdict "identical" then says that the rendering alone changed, and the
/// sidecar notes name the software that did. Single markers or bars moved by a pixel (0.4 -
/// 0.7) are below any useful tolerance: the data check sees them at any size.
inline constexpr double kDefaultTolerance = 3.0;

/// Rasterisation resolution of PDF pages (a koopinv figure page, 600 x 375 pt, gives 833 x 521
/// pixels).
inline constexpr double kPdfDpi = 100.0;

/// A file that cannot be compared: missing, unreadable, not a PNG or PDF, truncated, a sidecar
/// that is not one. what() names the file and says what is wrong. Bad input (exit code 2).
class FigureFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FigureKind { png, pdf };

/// "PNG" or "PDF".
QString figureKindName(FigureKind kind);

/// A PNG or PDF figure file, checked on opening: a PNG's chunks must reach IEND, a PDF must
/// end with %%EOF and Poppler must load it. Pages are decoded or rasterised one at a time, so
/// a long PDF is never held as images all at once. Throws FigureFileError.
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
  /// Page `index` (0-based) as an image: the PNG itself, or the PDF page rasterised at kPdfDpi.
  QImage page(int index) const;

 private:
  QString path_;
  FigureKind kind_ = FigureKind::png;
  QByteArray bytes_;
  std::unique_ptr<Poppler::Document> pdf_;
};

/// The kind of the figure at `path` by its content (and its name, when it ends in .png or
/// .pdf, which must agree). Throws FigureFileError.
FigureKind figureKindOf(const QString& path);

struct PixelComparison {
  QSize referenceSize, newSize;
  bool sameSize = false;
  double rms = 0.0;                ///< as defined above; 0 when the sizes differ (not compared)
  int maxDifference = 0;           ///< largest |a_pc - b_pc|, 0-255
  qint64 differingPixels = 0;      ///< pixels in which any channel differs
  double differingFraction = 0.0;  ///< differingPixels / n
  QRect changedRegion;             ///< bounding box of the differing pixels; empty when none
};

/// Compares two images by the definitions above.
PixelComparison comparePixels(const QImage& reference, const QImage& candidate);

/// The diff image: `candidate` greyed out and faded, the pixels that differ from `reference`
/// in a strong colour (kDiffStrong when some channel differs by at least kStrongDifference,
/// kDiffWeak for smaller differences: antialiasing, edges), and a frame (kDiffFrame) around
/// the region that changed. Requires images of the same size.
QImage differenceImage(const QImage& reference, const QImage& candidate);
inline constexpr int kStrongDifference = 64;
inline constexpr QRgb kDiffStrong = 0xffd7001e;  ///< red
inline constexpr QRgb kDiffWeak = 0xffff9900;    ///< orange
inline constexpr QRgb kDiffFrame = 0xff0059ff;   ///< blue

/// One series of a sidecar that differs from the reference's.
struct SeriesDifference {
  enum class Change { values, count, added, removed };
  QString name;
  Change change = Change::values;
  qint64 referenceCount = 0, newCount = 0;
  double maxAbsDifference = 0.0;  ///< values: the largest |a_i - b_i| (infinite for NaN against a number)
  qint64 index = -1;              ///< values: where it is
  double referenceValue = 0.0, newValue = 0.0;  ///< values: a_i and b_i there
  std::optional<double> t;        ///< values: the time at that index, when the figure plots one
  qint64 differingValues = 0;     ///< values: how many a_i != b_i
};

/// A field of the sidecar other than its series that differs: a note, not a difference.
struct SidecarNote {
  QString field, reference, candidate;  ///< values as compact JSON text
};

enum class DataVerdict { identical, withinTolerance, differs };

/// "identical", "within tolerance", "differs".
QString dataVerdictName(DataVerdict verdict);

struct DataComparison {
  DataVerdict verdict = DataVerdict::identical;
  double dataTolerance = 0.0;
  qsizetype seriesCompared = 0;    ///< series present on both sides
  double maxAbsDifference = 0.0;   ///< over the series present on both sides with equal counts
  std::vector<SeriesDifference> differences;  ///< beyond the tolerance, changed counts, added, removed
  std::vector<SidecarNote> notes;
};

/// Reads and checks a sidecar (a JSON object with a "series" array of {"name", "count",
/// "float64_le_base64" of 8 x count bytes}). Throws FigureFileError naming the file and field.
QJsonObject readSidecar(const QString& path);

/// Compares two sidecars read by readSidecar. `dataTolerance` >= 0 is absolute.
DataComparison compareSidecars(const QJsonObject& reference, const QJsonObject& candidate, double dataTolerance);

struct CompareOptions {
  double tolerance = kDefaultTolerance;  ///< RMS, 0-255
  double dataTolerance = 0.0;            ///< absolute, on the sidecars' values
  bool keepImages = true;                ///< encode the images for the summary page
};

/// The images of one page for the summary page, PNG-encoded; empty when not kept.
struct PageImages {
  QByteArray reference, candidate, diff;
  QByteArray thumbnail;  ///< of a page whose pixels are identical: the new page, small
};

struct PageComparison {
  int page = 1;  ///< 1-based
  PixelComparison pixels;
  bool withinTolerance = false;
  QByteArray diffPng;  ///< the diff image, when some pixel differs and the sizes agree
  PageImages images;
};

/// One figure file against its reference.
struct FigureComparison {
  QString reference, candidate;  ///< the paths
  FigureKind kind = FigureKind::png;
  int referencePages = 0, newPages = 0;
  std::vector<PageComparison> pages;  ///< the common pages
  double tolerance = kDefaultTolerance;
  /// Sidecars: both present (data set), neither (no data check), or one only (a difference).
  QString referenceSidecar, newSidecar;  ///< paths, empty when absent
  std::optional<DataComparison> data;
  bool pixelsIdentical = false;     ///< every common page pixel-identical, same page count
  bool pixelsWithinTolerance = false;
  bool differs = false;             ///< pixels beyond tolerance, a size or page count, data, a missing sidecar
  QStringList problems;             ///< what differs, one phrase each, for messages
};

/// The sidecar of a figure path: the same path with the extension replaced by .json.
QString sidecarPath(const QString& figurePath);

/// Compares a figure file with its reference, pages and sidecars (when beside the files).
/// Throws FigureFileError for either file or sidecar.
FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options);

/// The verdict of a comparison in words, one line each, as `koopinv compare` prints it and the
/// summary page shows it: the pixels (per page of a PDF), the data, the notes.
QStringList describeComparison(const FigureComparison& comparison);

/// Encodes an image as PNG (throws std::runtime_error when it cannot).
QByteArray pngBytes(const QImage& image);

/// One entry of the summary page: a figure compared, or one present on one side only.
struct SummaryEntry {
  enum class Status { differs, withinTolerance, identical, missingInNew, extraInNew };

  QString path;  ///< relative to REF and NEW (or the file name)
  Status status = Status::identical;
  std::optional<FigureComparison> comparison;  ///< when both sides have it
  QString onlySidePath;                        ///< missing/extra: the file on the side that has it
  std::vector<QByteArray> onlySide;            ///< missing/extra: its pages, PNG
};

/// The word of a status in the text, the JSON and the summary page: "differs", "within
/// tolerance", "identical", "missing in NEW", "extra in NEW".
QString statusName(SummaryEntry::Status status);

struct ComparisonSummary {
  QString reference, candidate;  ///< REF and NEW as given
  double tolerance = kDefaultTolerance;
  double dataTolerance = 0.0;
  std::vector<SummaryEntry> entries;  ///< in the order shown: differing first
  QStringList missingFiles, extraFiles, ignoredFiles;
};

/// The summary page: one self-contained HTML document (CSS inline, images as base64 data URIs,
/// no script, no external URL), every pair with reference, new and diff side by side, its
/// numbers and data verdict, differing pairs first.
QByteArray summaryHtml(const ComparisonSummary& summary);

}  // namespace koopinv::reports
