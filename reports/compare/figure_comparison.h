// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_comparison.h
/// A figure file against its reference, by its pixels (pixel_comparison.h) and, when both have
/// a sidecar (<stem>.json, written by renderReport), by the data it plots
/// (sidecar_comparison.h). Page k of a PDF is compared with page k of its reference
/// (figure_file.h rasterises them); a different page count is a difference, and the common
/// pages are still compared.

#include <optional>
#include <vector>

#include <QByteArray>
#include <QString>
#include <QStringList>

#include "reports/compare/default_tolerance.h"
#include "reports/compare/figure_file.h"
#include "reports/compare/pixel_comparison.h"
#include "reports/compare/sidecar_comparison.h"

namespace koopinv {
class WorkPool;
}

namespace koopinv::reports {

struct CompareOptions {
  double tolerance = kDefaultTolerance;  ///< RMS, 0-255
  double dataTolerance = 0.0;            ///< absolute, on the sidecars' values
  bool keepImages = true;                ///< encode the images for the summary page
  int threads = 0;                       ///< for compareInputs: 0 one per core; the result is the same with any
};

/// The images of one page for the summary page, PNG-encoded; empty when not kept.
struct PageImages {
  QByteArray reference, candidate, diff;
  /// Of a page whose pixels are identical: the new page, small; of two PNG files of the same
  /// bytes, which are not decoded, the new file itself (the summary page shows it scaled).
  QByteArray thumbnail;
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

/// Compares a figure file with its reference, pages and sidecars (when beside the files).
/// Throws FigureFileError for either file, InputError (readSidecar) for either sidecar.
FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options);

/// The same comparison, its pages compared on `pool` (none: on the calling thread, in order)
/// and its sidecars read through `sidecars` (none: read here). Two files that draw the same
/// pages (sameDrawing) have each page drawn once, from the reference; of an identical figure
/// the summary page shows the first page alone, so unless their data differ the later pages of
/// two such files are drawn only when their size in points is not the first page's (else they
/// are identical and of its size in pixels). The result, and the problem thrown when several
/// exist, are the same with any pool.
FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options, WorkPool* pool,
                                    SidecarCache* sidecars);

/// The fields among `notes` (sidecar fields other than the series that differ) when every one
/// of them is text a figure draws (caption, runs, report, figure: its title and caption), and
/// none names the software that drew it; else empty. With identical data, such a pair differs in
/// its text alone: `koopinv compare` says "only text changed".
QStringList textFieldsAlone(const std::vector<SidecarNote>& notes);

/// The verdict of a comparison in words, one line each, as `koopinv compare` prints it and the
/// summary page shows it: the pixels (per page of a PDF), the data, the notes.
QStringList describeComparison(const FigureComparison& comparison);

/// An RMS as text, to 4 significant digits, or more when 4 would put it on the other side of
/// the tolerance it was compared with.
QString rmsText(double rms, double tolerance);

}  // namespace koopinv::reports
