// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A test's own SQLite connection to a database file, to look inside it or change it behind
/// koopinv's back (a foreign table, a newer user_version, a failing trigger). Failures are test
/// failures, not exceptions.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include <gtest/gtest.h>
#include <QByteArray>
#include <QString>
#include <QtEndian>
#include <sqlite3.h>

namespace koopinv::testing {

/// A connection of the test's own to a database file; creates one only when asked.
class RawFile {
 public:
  explicit RawFile(const QString& path, bool create = false) {
    const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    EXPECT_EQ(sqlite3_open_v2(path.toUtf8().constData(), &db_, flags, nullptr), SQLITE_OK) << path.toStdString();
    sqlite3_busy_timeout(db_, 10000);
  }
  ~RawFile() { sqlite3_close(db_); }
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;

  void execute(const char* sql) {
    char* error = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql, nullptr, nullptr, &error), SQLITE_OK) << sql << ": " << (error ? error : "");
    sqlite3_free(error);
  }
  /// The integer in the first column of the first row; `sql` may use ?1 for `parameter`.
  std::int64_t integer(const char* sql, std::int64_t parameter = 0) {
    std::int64_t value = -1;
    query(sql, parameter, {}, {}, [&](sqlite3_stmt* row) { value = sqlite3_column_int64(row, 0); });
    return value;
  }
  /// The number in the first column of the first row, NaN without a row or for NULL; `sql`
  /// may use ?1 for `first` and ?2, ?3 for the texts `second` and `third` (an UPDATE ...
  /// RETURNING changes a value and reads it back).
  double real(const char* sql, std::int64_t first, const QString& second = {}, const QString& third = {}) {
    double value = std::nan("");
    bool seen = false;
    query(sql, first, second.toUtf8(), third.toUtf8(), [&](sqlite3_stmt* row) {
      if (!seen && sqlite3_column_type(row, 0) != SQLITE_NULL) value = sqlite3_column_double(row, 0);
      seen = true;
    });
    return value;
  }
  /// The little-endian float64 blob in the first column of the first row (cases.K,
  /// cases.singular_values); parameters as for real().
  std::vector<double> float64s(const char* sql, std::int64_t first, const QString& second = {}, const QString& third = {}) {
    std::vector<double> values;
    bool seen = false;
    query(sql, first, second.toUtf8(), third.toUtf8(), [&](sqlite3_stmt* row) {
      if (!seen) values = decoded(row, 0);
      seen = true;
    });
    return values;
  }
  /// A stored series (count little-endian float64) of the case `label` of run `id`.
  std::vector<double> series(std::int64_t id, const QString& label, const char* name) {
    std::vector<double> values;
    query("SELECT s.count, s.data FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = ?1 AND c.label = ?2 AND s.name = ?3",
          id, label.toUtf8(), name, [&](sqlite3_stmt* row) {
            values = decoded(row, 1);
            EXPECT_EQ(static_cast<std::int64_t>(values.size()), sqlite3_column_int64(row, 0));
          });
    return values;
  }

  /// Column `column` of `row`: little-endian float64.
  static std::vector<double> decoded(sqlite3_stmt* row, int column) {
    const auto* bytes = static_cast<const char*>(sqlite3_column_blob(row, column));
    const int size = sqlite3_column_bytes(row, column);
    EXPECT_EQ(size % 8, 0);
    std::vector<double> values(static_cast<std::size_t>(size / 8));
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::uint64_t bits = qFromLittleEndian<std::uint64_t>(bytes + 8 * i);
      std::memcpy(&values[i], &bits, 8);
    }
    return values;
  }

  void query(const char* sql, std::int64_t first, const QByteArray& second, const QByteArray& third,
             const std::function<void(sqlite3_stmt*)>& onRow) {
    sqlite3_stmt* statement = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db_, sql, -1, &statement, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(db_);
    const int parameters = sqlite3_bind_parameter_count(statement);
    if (parameters >= 1) sqlite3_bind_int64(statement, 1, first);
    if (parameters >= 2) sqlite3_bind_text(statement, 2, second.constData(), static_cast<int>(second.size()), SQLITE_TRANSIENT);
    if (parameters >= 3) sqlite3_bind_text(statement, 3, third.constData(), static_cast<int>(third.size()), SQLITE_TRANSIENT);
    int code;
    while ((code = sqlite3_step(statement)) == SQLITE_ROW) onRow(statement);
    EXPECT_EQ(code, SQLITE_DONE) << sql << ": " << sqlite3_errmsg(db_);
    sqlite3_finalize(statement);
  }

 private:
  sqlite3* db_ = nullptr;
};


}  // namespace koopinv::testing
