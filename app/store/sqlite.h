// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A thin RAII layer over SQLite's C API. Every call that can fail is checked: failure throws
/// DatabaseError with SQLite's message, so no result code can be ignored. Statements are
/// always prepared, with parameters bound, never built by concatenation.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <QByteArray>
#include <QString>

struct sqlite3;
struct sqlite3_stmt;

namespace koopinv::app {

class DatabaseError : public std::runtime_error {
 public:
  DatabaseError(const std::string& message, int code) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }  ///< SQLite's primary result code

 private:
  int code_;
};

class Statement;

class Connection {
 public:
  enum class Mode { readWrite, readWriteCreate };

  /// Opens `path`; throws DatabaseError when it cannot.
  Connection(const QString& path, Mode mode);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs SQL without parameters (schema, pragmas, transaction control).
  void execute(const char* sql);
  Statement prepare(const char* sql);
  std::int64_t lastInsertId() const;
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(sqlite3* db, const char* sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& operator=(Statement&&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);  ///< NaN and infinities are bound as NULL
  Statement& bind(int index, const QString& value);
  Statement& bind(int index, const QByteArray& blob);
  Statement& bindNull(int index);

  /// Advances to the next row; false when done.
  bool step();
  /// Steps a statement that returns no row.
  void run();
  void reset();

  bool isNull(int column) const;
  std::int64_t integer(int column) const;
  double real(int column) const;  ///< NULL reads as NaN
  QString text(int column) const;
  QByteArray blob(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// A write transaction (BEGIN IMMEDIATE, so the write lock is taken at once and waits under the
/// busy timeout), rolled back on destruction unless committed.
class Transaction {
 public:
  explicit Transaction(Connection& connection);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool done_ = false;
};

/// The version of the SQLite library in use.
QString sqliteVersion();

}  // namespace koopinv::app
