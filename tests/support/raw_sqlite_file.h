// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A test's own SQLite connection to a database file, to look inside it or change it behind
/// koopinv's back (a foreign table, a newer user_version, a failing trigger). Failures are test
/// failures, not exceptions.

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
  /// A stored series (count little-endian float64) of the case `label` of run `id`.
  std::vector<double> series(std::int64_t id, const QString& label, const char* name) {
    std::vector<double> values;
    query("SELECT s.count, s.data FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = ?1 AND c.label = ?2 AND s.name = ?3",
          id, label.toUtf8(), name, [&](sqlite3_stmt* row) {
            const auto* bytes = static_cast<const char*>(sqlite3_column_blob(row, 1));
            values.resize(static_cast<std::size_t>(sqlite3_column_int64(row, 0)));
            EXPECT_EQ(sqlite3_column_bytes(row, 1), static_cast<int>(values.size() * 8));
            for (std::size_t i = 0; i < values.size(); ++i) {
              const std::uint64_t bits = qFromLittleEndian<std::uint64_t>(bytes + 8 * i);
              std::memcpy(&values[i], &bits, 8);
            }
          });
    return values;
  }

 private:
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

  sqlite3* db_ = nullptr;
};


}  // namespace koopinv::testing
