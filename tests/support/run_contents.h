// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The results a database holds, as text a test compares: for every complete run (by study and
/// seed) its study document and, per entry, every result column, metric and series, with
/// floating-point values and BLOBs written as their bytes. Two databases with equal contents hold
/// the same numbers bit for bit; ids, times, hosts and commands are left out (they may differ).

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include <QString>
#include <sqlite3.h>

#include "tests/support/raw_sqlite_file.h"

namespace koopinv::testing {

/// A column as exact text: REAL as the hex of its IEEE 754 bits, BLOB as hex, NULL as "NULL".
inline std::string exactColumn(sqlite3_stmt* row, int column) {
  static const char* digits = "0123456789abcdef";
  switch (sqlite3_column_type(row, column)) {
    case SQLITE_NULL: return "NULL";
    case SQLITE_INTEGER: return std::to_string(sqlite3_column_int64(row, column));
    case SQLITE_FLOAT: {
      const double value = sqlite3_column_double(row, column);
      std::uint64_t bits = 0;
      std::memcpy(&bits, &value, sizeof bits);
      std::string text = "f";
      for (int shift = 60; shift >= 0; shift -= 4) text += digits[(bits >> shift) & 0xF];
      return text;
    }
    case SQLITE_BLOB: {
      const auto* bytes = static_cast<const unsigned char*>(sqlite3_column_blob(row, column));
      const int size = sqlite3_column_bytes(row, column);
      std::string text = "x";
      for (int i = 0; i < size; ++i) (text += digits[bytes[i] >> 4]) += digits[bytes[i] & 0xF];
      return text;
    }
    default: return std::string(reinterpret_cast<const char*>(sqlite3_column_text(row, column)));
  }
}

/// "<study> seed <seed>" -> the run's results as text (see the file comment).
inline std::map<std::string, std::string> runContents(const QString& path) {
  RawFile file(path);
  std::map<std::string, std::string> runs;
  const auto rows = [&](const char* sql) {
    file.query(sql, 0, {}, {}, [&](sqlite3_stmt* row) {
      const std::string key = exactColumn(row, 0) + " seed " + exactColumn(row, 1);
      std::string& text = runs[key];
      for (int c = 2; c < sqlite3_column_count(row); ++c) (text += exactColumn(row, c)) += c + 1 < sqlite3_column_count(row) ? "|" : "\n";
    });
  };
  rows("SELECT study, seed, 'study', study_document, source, status FROM runs ORDER BY study, seed");
  rows("SELECT r.study, r.seed, 'case', c.position, c.label, c.overrides, c.method, c.status, c.experiments, c.rank, "
       "c.threshold, c.residual, c.K, c.singular_values, c.diverged_at, c.case_label, c.reference, c.design, c.lambda "
       "FROM cases c JOIN runs r ON r.id = c.run_id ORDER BY r.study, r.seed, c.position");
  rows("SELECT r.study, r.seed, 'metric', c.position, m.name, m.value FROM metrics m JOIN cases c ON c.id = m.case_id "
       "JOIN runs r ON r.id = c.run_id ORDER BY r.study, r.seed, c.position, m.name");
  rows("SELECT r.study, r.seed, 'series', c.position, s.name, s.count, s.data FROM series s JOIN cases c ON c.id = s.case_id "
       "JOIN runs r ON r.id = c.run_id ORDER BY r.study, r.seed, c.position, s.name");
  return runs;
}

}  // namespace koopinv::testing
