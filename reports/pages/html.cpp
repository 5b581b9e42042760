// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/pages/html.h"

#include <cmath>

namespace koopinv::reports::pages {

QString esc(const QString& text) { return text.toHtmlEscaped(); }

QString number(double value, int digits) {
  return std::isfinite(value) ? QString::number(value, 'g', digits) : QStringLiteral("n/a");
}

}  // namespace koopinv::reports::pages
