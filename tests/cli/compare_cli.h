// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// koopinv compare end to end, what its tests share: the real binary (koopinv), the reports of
/// a real run of paper-disturbed made lazily in one temporary directory (reports(): the
/// reference, one whose data differs, one whose change is too small for a pixel, one drawn with
/// text antialiasing off, one retitled), and compare's text and JSON. Needs KOOPINV_BINARY.

#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtEndian>

#include <sqlite3.h>

// GoogleTest prints Qt's strings readably in failure messages (found by ADL).
QT_BEGIN_NAMESPACE
inline void PrintTo(const QString& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
inline void PrintTo(const QByteArray& text, std::ostream* os) { *os << '"' << text.toStdString() << '"'; }
QT_END_NAMESPACE

namespace koopinv::testing::compare_cli {


struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// koopinv as a user runs it: no display, no QT_QPA_PLATFORM, in `dir`, KOOPINV_DB inside it.
inline Outcome koopinv(const QString& dir, const QStringList& arguments, const std::map<QString, QString>& more = {}) {
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) environment.remove(QString::fromLatin1(name));
  environment.insert(QStringLiteral("KOOPINV_DB"), QDir(dir).filePath(QStringLiteral("koopinv.sqlite")));
  for (const auto& [name, value] : more) environment.insert(name, value);
  QProcess process;
  process.setProcessEnvironment(environment);
  process.setWorkingDirectory(dir);
  process.start(QStringLiteral(KOOPINV_BINARY), arguments);
  EXPECT_TRUE(process.waitForFinished(120000)) << arguments.join(' ').toStdString();
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1, process.readAllStandardOutput(),
          process.readAllStandardError()};
}

inline QJsonObject parseObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << ": " << bytes.left(300).toStdString();
  return document.object();
}

inline QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

inline void writeFile(const QString& path, const QByteArray& bytes) {
  QDir().mkpath(QFileInfo(path).absolutePath());
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(file.write(bytes), bytes.size());
}

inline void copyTree(const QString& from, const QString& to) {
  QDirIterator it(from, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString path = it.next();
    writeFile(QDir(to).filePath(QDir(from).relativeFilePath(path)), readFile(path));
  }
}

/// The stored series `name` of run 1's only case, as SQLite holds it (count float64, LE).
class StoredSeries {
 public:
  explicit StoredSeries(const QString& path) {
    EXPECT_EQ(sqlite3_open_v2(path.toUtf8().constData(), &db_, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
    sqlite3_busy_timeout(db_, 10000);
  }
  ~StoredSeries() { sqlite3_close(db_); }
  StoredSeries(const StoredSeries&) = delete;
  StoredSeries& operator=(const StoredSeries&) = delete;

  std::vector<double> read(const char* name) {
    std::vector<double> values;
    sqlite3_stmt* statement = prepare("SELECT s.count, s.data FROM series s JOIN cases c ON c.id = s.case_id WHERE c.run_id = 1 AND s.name = ?1");
    sqlite3_bind_text(statement, 1, name, -1, SQLITE_TRANSIENT);
    if (sqlite3_step(statement) == SQLITE_ROW) {
      values.resize(static_cast<std::size_t>(sqlite3_column_int64(statement, 0)));
      const auto* bytes = static_cast<const char*>(sqlite3_column_blob(statement, 1));
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::uint64_t bits = qFromLittleEndian<std::uint64_t>(bytes + 8 * i);
        std::memcpy(&values[i], &bits, 8);
      }
    }
    sqlite3_finalize(statement);
    EXPECT_FALSE(values.empty()) << name;
    return values;
  }

  void write(const char* name, const std::vector<double>& values) {
    QByteArray blob(static_cast<qsizetype>(8 * values.size()), '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, &values[i], 8);
      qToLittleEndian(bits, blob.data() + 8 * i);
    }
    sqlite3_stmt* statement = prepare("UPDATE series SET data = ?2 WHERE name = ?1 AND case_id IN (SELECT id FROM cases WHERE run_id = 1)");
    sqlite3_bind_text(statement, 1, name, -1, SQLITE_TRANSIENT);
    sqlite3_bind_blob(statement, 2, blob.constData(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(statement), SQLITE_DONE) << sqlite3_errmsg(db_);
    sqlite3_finalize(statement);
    EXPECT_EQ(sqlite3_changes(db_), 1);
  }

 private:
  sqlite3_stmt* prepare(const char* sql) {
    sqlite3_stmt* statement = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql, -1, &statement, nullptr), SQLITE_OK) << sqlite3_errmsg(db_);
    return statement;
  }
  sqlite3* db_ = nullptr;
};

constexpr double kBumpTime = 70.0;  ///< where the edited series changes most
constexpr double kBump = 0.05;      ///< by how much

/// One run of paper-disturbed and the reports drawn from it, made on first use.
struct Reports {
  QTemporaryDir dir;
  QString db = dir.filePath(QStringLiteral("koopinv.sqlite"));

  QString path(const QString& name) const { return dir.filePath(name); }
  /// The report folder <out>/paper-disturbed-1.
  QString folder(const QString& out) const { return path(out + QStringLiteral("/paper-disturbed-1")); }

  /// `koopinv run`'s own report: the references.
  const QString& reference() {
    if (reference_.isEmpty()) {
      const Outcome run = koopinv(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--out"), QStringLiteral("ref")});
      EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
      original_ = StoredSeries(db).read("y_d");
      reference_ = folder(QStringLiteral("ref"));
    }
    return reference_;
  }

  /// The same run drawn again by `koopinv report` (with `environment`), after `edit` of the
  /// stored y_d (the original values in, the stored ones out).
  QString redrawn(const QString& out, const std::function<void(std::vector<double>&)>& edit = {},
                  const std::map<QString, QString>& environment = {}, const QString& format = QStringLiteral("all")) {
    reference();
    {
      StoredSeries stored(db);
      std::vector<double> yd = original_;
      if (edit) edit(yd);
      stored.write("y_d", yd);
    }
    const Outcome report = koopinv(dir.path(), {QStringLiteral("report"), QStringLiteral("1"), QStringLiteral("--out"), out,
                                                QStringLiteral("--format"), format}, environment);
    EXPECT_EQ(report.exitCode, 0) << report.err.toStdString();
    return folder(out);
  }

  /// y_d with a smooth bump of kBump at t = kBumpTime.
  const QString& changed() {
    if (changed_.isEmpty())
      changed_ = redrawn(QStringLiteral("changed"), [](std::vector<double>& yd) {
        for (std::size_t i = 0; i < yd.size(); ++i) {
          const double t = 0.01 * static_cast<double>(i);
          yd[i] += kBump * std::exp(-std::pow((t - kBumpTime) / 2.0, 2));
        }
      });
    return changed_;
  }

  /// y_d with one value changed by 1e-9, far below a pixel (PNG only).
  const QString& tiny() {
    if (tiny_.isEmpty())
      tiny_ = redrawn(QStringLiteral("tiny"), [](std::vector<double>& yd) { yd[5000] += 1e-9; }, {}, QStringLiteral("png"));
    return tiny_;
  }

  /// The same data drawn with the antialiasing of text switched off by fontconfig (PNG only).
  const QString& textAliased() {
    if (textAliased_.isEmpty()) {
      const QString conf = path(QStringLiteral("no-antialiasing.conf"));
      writeFile(conf, "<?xml version=\"1.0\"?>\n<!DOCTYPE fontconfig SYSTEM \"fonts.dtd\">\n<fontconfig>\n"
                      "  <include ignore_missing=\"yes\">/etc/fonts/fonts.conf</include>\n"
                      "  <match target=\"font\"><edit name=\"antialias\" mode=\"assign\"><bool>false</bool></edit></match>\n"
                      "</fontconfig>\n");
      textAliased_ = redrawn(QStringLiteral("aliased"), {}, {{QStringLiteral("FONTCONFIG_FILE"), conf}}, QStringLiteral("png"));
    }
    return textAliased_;
  }

  /// The same data with another title: the run's study renamed in the database (SQLite's own
  /// C API), drawn, and named back (PNG only). The titles, captions and the sidecars' "runs"
  /// name the new study; every series is the same.
  const QString& retitled() {
    if (retitled_.isEmpty()) {
      reference();
      StoredSeries(db).write("y_d", original_);
      const auto rename = [&](const char* sql) {
        sqlite3* handle = nullptr;
        ASSERT_EQ(sqlite3_open_v2(db.toUtf8().constData(), &handle, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
        sqlite3_busy_timeout(handle, 10000);
        EXPECT_EQ(sqlite3_exec(handle, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(handle);
        EXPECT_EQ(sqlite3_changes(handle), 1);
        sqlite3_close(handle);
      };
      rename("UPDATE runs SET study = 'paper-disturbed-renamed' WHERE id = 1");
      const Outcome report = koopinv(dir.path(), {QStringLiteral("report"), QStringLiteral("1"), QStringLiteral("--out"),
                                                  QStringLiteral("retitled"), QStringLiteral("--format"), QStringLiteral("png")});
      EXPECT_EQ(report.exitCode, 0) << report.err.toStdString();
      rename("UPDATE runs SET study = 'paper-disturbed' WHERE id = 1");
      retitled_ = path(QStringLiteral("retitled/paper-disturbed-renamed-1"));
    }
    return retitled_;
  }

 private:
  std::vector<double> original_;
  QString reference_, changed_, tiny_, textAliased_, retitled_;
};

inline Reports& reports() {
  static Reports r;
  return r;
}

inline Outcome compare(const QStringList& arguments) {
  return koopinv(reports().dir.path(), QStringList{QStringLiteral("compare")} + arguments);
}

inline QJsonObject compareJson(const QStringList& arguments, int expectedExit) {
  const Outcome outcome = compare(arguments + QStringList{QStringLiteral("--json")});
  EXPECT_EQ(outcome.exitCode, expectedExit) << outcome.out.left(2000).toStdString() << outcome.err.toStdString();
  return parseObject(outcome.out);
}

/// The entry of `path` in compare's JSON.
inline QJsonObject figure(const QJsonObject& result, const QString& path) {
  for (const QJsonValue& f : result[QStringLiteral("figures")].toArray())
    if (f[QStringLiteral("path")].toString() == path) return f.toObject();
  ADD_FAILURE() << "no figure " << path.toStdString();
  return {};
}

inline QString in(const QString& folder, const char* file) { return QDir(folder).filePath(QString::fromLatin1(file)); }

}  // namespace koopinv::testing::compare_cli
