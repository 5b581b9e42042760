// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// GoogleTest prints Qt's strings and dates readably in failure messages (found by ADL: QString
/// and QDateTime live in the global namespace). Every test file that compares them includes
/// this, so that all of a test program prints them the same way.

#include <ostream>

#include <QDateTime>
#include <QString>

inline void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
inline void PrintTo(const QDateTime& time, std::ostream* os) { *os << time.toString(Qt::ISODateWithMs).toStdString(); }
