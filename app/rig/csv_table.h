// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Numeric CSV files: the experiment plans koopinv writes and the measurements it reads back.
///
/// Format: UTF-8 text, comma-separated, one header line naming the columns, then one line per
/// sample with a finite number in every cell. Numbers are written with at most 17 significant
/// digits: the shortest text that reads back to the same double (lossless). The decimal point is '.': a decimal comma (`0,5`) cannot
/// be told from two cells of a comma-separated file and is refused with a hint, as is a
/// semicolon-separated file. Blank lines, surrounding spaces and Windows line ends are accepted;
/// a leading UTF-8 byte-order mark is skipped.
///
/// Every rejection is an InputError whose path is `<file>:<line>` (line 1 is the header) and
/// whose reason says what was expected and what was found.

#include <vector>

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace koopinv::app {

/// A table read from a file.
struct CsvTable {
  QString path;
  QStringList header;                        ///< the columns, as found
  std::vector<std::vector<double>> columns;  ///< one per header entry
  std::vector<int> lines;                    ///< the file line of each row, for messages

  /// The column named `name`; it must be in the header.
  const std::vector<double>& column(const QString& name) const;
  bool has(const QString& name) const { return header.contains(name); }
  std::size_t rows() const { return lines.size(); }
};

/// Reads `path`. The header must be the `required` columns in that order, optionally followed
/// by any of the `optional` ones (each at most once). Throws InputError.
CsvTable readCsv(const QString& path, const QStringList& required, const QStringList& optional = {});

/// The same, from text already read (`path` names it in messages).
CsvTable parseCsv(const QByteArray& text, const QString& path, const QStringList& required,
                  const QStringList& optional = {});

/// The text of a table: the header, then the columns (equal lengths), each number the shortest
/// text that reads back to the same double.
QByteArray csvText(const QStringList& header, const std::vector<std::vector<double>>& columns);

}  // namespace koopinv::app
