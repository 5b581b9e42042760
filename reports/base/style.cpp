// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/base/style.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <QFontDatabase>
#include <QStringList>

namespace koopinv::reports {

const Style& style() {
  static const Style s;
  return s;
}

QFont styleFont(double points, bool bold) {
  QFont font(style().family);
  font.setPointSizeF(points);
  font.setBold(bold);
  font.setHintingPreference(QFont::PreferNoHinting);
  return font;
}

void registerFonts() {
  static bool done = false;
  if (done) return;
  for (const char* file : {":/fonts/DejaVuSans.ttf", ":/fonts/DejaVuSans-Bold.ttf",
                           ":/fonts/DejaVuSans-Oblique.ttf", ":/fonts/DejaVuSansMono.ttf"}) {
    if (QFontDatabase::addApplicationFont(QString::fromLatin1(file)) < 0)
      throw std::runtime_error(std::string("cannot load the bundled font ") + file);
  }
  const QStringList families = QFontDatabase::families();
  for (const QString& family : {style().family, style().monoFamily}) {
    if (!families.contains(family))
      throw std::runtime_error("the font family " + family.toStdString() + " is not available after registering the bundled fonts");
  }
  done = true;
}

QColor viridis(double t) {
  // Viridis at 9 evenly spaced points (matplotlib's table), linearly interpolated.
  static constexpr std::array<std::array<double, 3>, 9> table{{{0.267004, 0.004874, 0.329415},
                                                               {0.277018, 0.185228, 0.489898},
                                                               {0.230341, 0.344074, 0.557123},
                                                               {0.172719, 0.448791, 0.557885},
                                                               {0.127568, 0.566949, 0.550556},
                                                               {0.134692, 0.658636, 0.517649},
                                                               {0.266941, 0.748751, 0.440573},
                                                               {0.477504, 0.821444, 0.318195},
                                                               {0.993248, 0.906157, 0.143936}}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * (table.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), table.size() - 2);
  const double f = t - static_cast<double>(i);
  const auto mix = [&](int c) { return table[i][c] + f * (table[i + 1][c] - table[i][c]); };
  return QColor::fromRgbF(static_cast<float>(mix(0)), static_cast<float>(mix(1)), static_cast<float>(mix(2)));
}

}  // namespace koopinv::reports
