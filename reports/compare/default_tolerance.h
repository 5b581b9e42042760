// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file default_tolerance.h
/// The default pixel tolerance of `koopinv compare`, alone in a header so that the command line
/// can print it without loading the drawing module (reports/render_module.h).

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

}  // namespace koopinv::reports
