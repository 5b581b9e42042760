// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file shortest_text.h
/// A double as the shortest text that reads back to the same double, in the 'g' style
/// (0.5, 1e-05, 1e+20): the numbers koopinv writes into CSV files and comparison verdicts.
/// (Messages from core use core/number_text.h, whose shortest form may choose fixed notation
/// where this one chooses an exponent.)

#include <QLocale>
#include <QString>

namespace koopinv {

inline QString shortestText(double value) { return QString::number(value, 'g', QLocale::FloatingPointShortest); }

}  // namespace koopinv
