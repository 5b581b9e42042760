// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/rig/csv_table.h"

#include <cmath>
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
  QByteArray body = text;
  if (body.startsWith("\xEF\xBB\xBF")) body.remove(0, 3);  // UTF-8 byte-order mark
  const QList<QByteArray> lines = body.split('\n');
  CsvTable table;
  table.path = path;
  int header = 0;  // the header's line number
  for (qsizetype i = 0; i < lines.size(); ++i) {
    const QByteArray line = lines[i].trimmed();
    if (line.isEmpty()) continue;
    const int number = static_cast<int>(i) + 1;
    if (header == 0) {
      header = number;
      const QStringList found = cells(line);
      bool ok = found.size() >= required.size() && found.mid(0, required.size()) == required;
      for (qsizetype c = required.size(); ok && c < found.size(); ++c)
        ok = optional.contains(found[c]) && found.count(found[c]) == 1;
      if (!ok) throw InputError(at(path, number), headerProblem(found, required, optional));
      table.header = found;
      table.columns.resize(static_cast<std::size_t>(found.size()));
      continue;
    }
    const QStringList row = cells(line);
    if (row.size() != table.header.size()) {
      QString reason = QStringLiteral("expected %1 cells (%2), got %3")
                           .arg(table.header.size())
                           .arg(table.header.join(QLatin1Char(',')))
                           .arg(row.size());
      if (row.size() > table.header.size())
        reason += QStringLiteral(": a decimal comma? Numbers are read with '.', e.g. 0.5 and not 0,5");
      throw InputError(at(path, number), reason);
    }
    for (qsizetype c = 0; c < row.size(); ++c) {
      bool ok = false;
      const double value = row[c].toDouble(&ok);
      if (!ok || !std::isfinite(value)) {
        const QString got = row[c].isEmpty() ? QStringLiteral("an empty cell") : quoted(row[c]);
        throw InputError(at(path, number),
                         QStringLiteral("column %1: expected a finite number, got %2").arg(table.header[c], got));
      }
      table.columns[static_cast<std::size_t>(c)].push_back(value);
    }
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
