// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/rig/csv_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <QLocale>

#include "common/errors.h"
#include "common/files.h"
#include "common/shortest_text.h"

namespace koopinv::app {
namespace {

QString at(const QString& path, int line) { return QStringLiteral("%1:%2").arg(path).arg(line); }

QStringList cells(const QByteArray& line) {
  QStringList result;
  for (const QByteArray& cell : line.split(','))
    result << QString::fromUtf8(cell).trimmed();
  return result;
}

/// The bytes QByteArray::trimmed removes.
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// The number in [begin, end) when it is written plainly, as csvText and most writers write
/// numbers: -?D+(.D+)?([eE][+-]?D+)? with D a decimal digit, and its value is zero or a normal
/// double. std::from_chars rounds correctly, as QString::toDouble does: the same double. Anything
/// else (a leading '+', ".5", a subnormal, an overflow, text) returns false and is left to
/// QString::toDouble, which decides what it accepts and what the message says.
bool plainNumber(const char* begin, const char* end, double& value) {
  const char* p = begin;
  if (p != end && *p == '-') ++p;
  const char* digits = p;
  bool nonZero = false;
  while (p != end && isDigit(*p)) nonZero |= *p++ != '0';
  if (p == digits) return false;
  if (p != end && *p == '.') {
    const char* fraction = ++p;
    while (p != end && isDigit(*p)) nonZero |= *p++ != '0';
    if (p == fraction) return false;
  }
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    if (p != end && (*p == '+' || *p == '-')) ++p;
    const char* exponent = p;
    while (p != end && isDigit(*p)) ++p;
    if (p == exponent) return false;
  }
  if (p != end) return false;
  const std::from_chars_result read = std::from_chars(begin, end, value);
  if (read.ec != std::errc() || read.ptr != end) return false;
  return value == 0.0 ? !nonZero : std::isnormal(value);
}

/// Reads the data line [begin, end) (trimmed, not empty) into `row`, one value per column, when
/// every cell is a plain number (plainNumber, between spaces); false otherwise.
bool plainRow(const char* begin, const char* end, std::vector<double>& row) {
  std::size_t c = 0;
  for (const char* cell = begin;; ++cell) {
    const char* comma = static_cast<const char*>(std::memchr(cell, ',', static_cast<std::size_t>(end - cell)));
    const char* stop = comma ? comma : end;
    const char* first = cell;
    const char* last = stop;
    while (first != last && isSpace(*first)) ++first;
    while (last != first && isSpace(last[-1])) --last;
    if (c == row.size() || !plainNumber(first, last, row[c])) return false;
    ++c;
    if (!comma) break;
    cell = comma;
  }
  return c == row.size();
}

QString quoted(const QString& text) {
  constexpr qsizetype kLongest = 40;
  return QLatin1Char('"') + (text.size() > kLongest ? text.left(kLongest - 3) + QStringLiteral("...") : text) +
         QLatin1Char('"');
}

/// Why `found` is not the expected header, in words.
QString headerProblem(const QStringList& found, const QStringList& required, const QStringList& optional) {
  const QString expected = required.join(QLatin1Char(',')) +
                           (optional.isEmpty() ? QString() : QStringLiteral(" (then any of %1)").arg(optional.join(QLatin1Char(','))));
  const QString got = found.join(QLatin1Char(','));
  const QString prefix = QStringLiteral("expected the header %1, got %2").arg(expected, quoted(got));
  if (found.size() == 1 && found.front().contains(QLatin1Char(';')))
    return prefix + QStringLiteral(" (cells are separated by ',', not ';')");
  for (const QString& name : required)
    if (!found.contains(name)) return prefix + QStringLiteral(" (column %1 is missing)").arg(name);
  for (const QString& name : found)
    if (!required.contains(name) && !optional.contains(name))
      return prefix + QStringLiteral(" (column %1 is not expected)").arg(name.isEmpty() ? QStringLiteral("\"\"") : name);
  for (const QString& name : found)
    if (found.count(name) > 1) return prefix + QStringLiteral(" (column %1 appears twice)").arg(name);
  return prefix + QStringLiteral(" (the columns are in another order)");
}

}  // namespace

const std::vector<double>& CsvTable::column(const QString& name) const {
  const qsizetype i = header.indexOf(name);
  if (i < 0) throw std::logic_error("CsvTable::column: no column " + name.toStdString());
  return columns[static_cast<std::size_t>(i)];
}

CsvTable parseCsv(const QByteArray& text, const QString& path, const QStringList& required,
                  const QStringList& optional) {
  QByteArrayView body(text);
  if (body.startsWith("\xEF\xBB\xBF")) body = body.sliced(3);  // UTF-8 byte-order mark
  CsvTable table;
  table.path = path;
  int header = 0;  // the header's line number
  std::vector<double> row;
  // Line by line as QByteArray::split('\n') cuts them, each trimmed as QByteArray::trimmed does.
  const char* const end = body.data() + body.size();
  int number = 0;
  for (const char* start = body.data(); start != nullptr;) {
    const char* newline = static_cast<const char*>(std::memchr(start, '\n', static_cast<std::size_t>(end - start)));
    const char* stop = newline ? newline : end;
    const char* first = start;
    const char* last = stop;
    start = newline ? newline + 1 : nullptr;
    ++number;
    while (first != last && isSpace(*first)) ++first;
    while (last != first && isSpace(last[-1])) --last;
    if (first == last) continue;
    if (header == 0) {
      header = number;
      const QStringList found = cells(QByteArray(first, last - first));
      bool ok = found.size() >= required.size() && found.mid(0, required.size()) == required;
      for (qsizetype c = required.size(); ok && c < found.size(); ++c)
        ok = optional.contains(found[c]) && found.count(found[c]) == 1;
      if (!ok) throw InputError(at(path, number), headerProblem(found, required, optional));
      table.header = found;
      table.columns.resize(static_cast<std::size_t>(found.size()));
      row.resize(table.columns.size());
      // One row a line, at most: room for them all, counted once.
      const std::size_t lines = static_cast<std::size_t>(std::count(start ? start : end, end, '\n')) + 1;
      for (std::vector<double>& column : table.columns) column.reserve(lines);
      table.lines.reserve(lines);
      continue;
    }
    if (plainRow(first, last, row)) {
      for (std::size_t c = 0; c < row.size(); ++c) table.columns[c].push_back(row[c]);
      table.lines.push_back(number);
      continue;
    }
    // Anything else is read, or refused with its message, by Qt's reading of numbers.
    const QStringList cellsOfRow = cells(QByteArray(first, last - first));
    if (cellsOfRow.size() != table.header.size()) {
      QString reason = QStringLiteral("expected %1 cells (%2), got %3")
                           .arg(table.header.size())
                           .arg(table.header.join(QLatin1Char(',')))
                           .arg(cellsOfRow.size());
      if (cellsOfRow.size() > table.header.size())
        reason += QStringLiteral(": a decimal comma? Numbers are read with '.', e.g. 0.5 and not 0,5");
      throw InputError(at(path, number), reason);
    }
    for (qsizetype c = 0; c < cellsOfRow.size(); ++c) {
      bool ok = false;
      const double value = cellsOfRow[c].toDouble(&ok);
      if (!ok || !std::isfinite(value)) {
        const QString got = cellsOfRow[c].isEmpty() ? QStringLiteral("an empty cell") : quoted(cellsOfRow[c]);
        throw InputError(at(path, number),
                         QStringLiteral("column %1: expected a finite number, got %2").arg(table.header[c], got));
      }
      row[static_cast<std::size_t>(c)] = value;
    }
    for (std::size_t c = 0; c < row.size(); ++c) table.columns[c].push_back(row[c]);
    table.lines.push_back(number);
  }
  if (header == 0)
    throw InputError(at(path, 1), QStringLiteral("expected the header %1, got an empty file").arg(required.join(QLatin1Char(','))));
  if (table.lines.empty())
    throw InputError(at(path, header + 1), QStringLiteral("expected at least one row of numbers after the header, got none"));
  return table;
}

CsvTable readCsv(const QString& path, const QStringList& required, const QStringList& optional) {
  return parseCsv(readWholeFile(path), path, required, optional);
}

QByteArray csvText(const QStringList& header, const std::vector<std::vector<double>>& columns) {
  if (columns.size() != static_cast<std::size_t>(header.size()))
    throw std::logic_error("csvText: one column per header entry");
  QByteArray text = header.join(QLatin1Char(',')).toUtf8() + '\n';
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (const std::vector<double>& c : columns)
    if (c.size() != rows) throw std::logic_error("csvText: columns of unequal length");
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) text += ',';
      const double x = columns[c][r];
      // Qt writes -0.0 as "0"; the sign is kept, as every other bit is.
      text += x == 0.0 && std::signbit(x) ? QByteArray("-0") : shortestText(x).toLatin1();
    }
    text += '\n';
  }
  return text;
}

}  // namespace koopinv::app
