// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file style.h
/// The one style sheet of every figure and report page: palette, fonts, sizes, line widths and
/// the colour map. The font ships in assets/fonts (compiled in as the resources
/// :/fonts/*.ttf) and is registered by registerFonts() before anything is drawn, so figures
/// look the same on every machine and never fall back to boxes.

#include <QColor>
#include <QFont>
#include <QSize>
#include <QString>

namespace koopinv::reports {

struct Style {
  // Fonts (points at the figure's 96 dpi logical resolution).
  QString family = QStringLiteral("DejaVu Sans");
  QString monoFamily = QStringLiteral("DejaVu Sans Mono");
  QString fontVersion = QStringLiteral("2.37");  ///< of the files in assets/fonts (fonts-dejavu-core)
  double titleSize = 13.0;
  double labelSize = 11.0;
  double tickSize = 9.5;
  double legendSize = 9.5;

  // Figure size in pixels (PNG) and the logical size used for vector PDF figures.
  QSize pngSize{1600, 1000};
  QSize logicalSize{800, 500};  ///< PNG = logical x 2

  // Line widths (logical pixels).
  double thinLine = 0.8;
  double line = 1.6;
  double referenceLine = 1.0;

  // Palette (colour-blind safe, after Okabe and Ito).
  QColor desired{0, 0, 0};            ///< y_d
  QColor measured{86, 180, 233};      ///< y with output noise (thin)
  QColor clean{213, 94, 0};           ///< C x, the noise-free output
  QColor input{0, 114, 178};          ///< u
  QColor bound{204, 121, 167};        ///< reference lines (the paper's 0.05)
  QColor window{230, 230, 230};       ///< the evaluation window's shading
  QColor grid{220, 220, 220};
  QColor axis{60, 60, 60};
  QColor series[6] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}};
  /// One colour per case in figures that overlay every case of a study: `series`, then three of
  /// Paul Tol's colour-blind safe "muted" scheme (wine, olive, indigo); beyond nine, dashed.
  QColor cases[9] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
                     {136, 34, 85}, {153, 153, 51}, {51, 34, 136}};
};

/// The house style.
const Style& style();

/// A font of the style's family at `points`, optionally bold.
QFont styleFont(double points, bool bold = false);

/// Registers the bundled fonts with Qt. Throws std::runtime_error when a font cannot be loaded
/// or its family is not then available: a missing font is an error, not boxes.
void registerFonts();

/// The viridis colour map at t in [0, 1] (clamped).
QColor viridis(double t);

}  // namespace koopinv::reports
