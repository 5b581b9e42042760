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

#include "reports/compare/figure_file.h"
#include "reports/compare/pixel_comparison.h"
#include "reports/compare/sidecar_comparison.h"

namespace koopinv::reports {

/// The default RMS tolerance of `koopinv compare`, on 0-255 values as pixel_comparison.h
/// defines them.
///
/// Calibrated on koopinv's own figures, drawn as savePng draws them (1600 x 1000; Qt 6.4.2,
/// QCustomPlot 2.1.0, DejaVu Sans 2.37) from a real run of paper-disturbed; the test
/// Calibration.* in tests/reports/compare/test_calibration.cpp measures and prints these
/// numbers:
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

/// Compares a figure file with its reference, pages and sidecars (when beside the files).
/// Throws FigureFileError for either file, InputError (readSidecar) for either sidecar.
FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options);

/// The verdict of a comparison in words, one line each, as `koopinv compare` prints it and the
/// summary page shows it: the pixels (per page of a PDF), the data, the notes.
QStringList describeComparison(const FigureComparison& comparison);

/// An RMS as text, to 4 significant digits, or more when 4 would put it on the other side of
/// the tolerance it was compared with.
QString rmsText(double rms, double tolerance);

}  // namespace koopinv::reports
