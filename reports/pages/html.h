// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file html.h
/// The HTML of report.pdf's text pages (internal to reports/pages): escaping, numbers in
/// tables, the table style. QTextDocument lays the HTML out (report_pdf.h).

#include <QString>

namespace koopinv::reports::pages {

/// The report's table style.
inline constexpr const char* kTableStyle = "border-collapse: collapse;";

/// `text` escaped for HTML.
QString esc(const QString& text);

/// `value` with `digits` significant digits, "n/a" when not finite.
QString number(double value, int digits = 4);

}  // namespace koopinv::reports::pages
