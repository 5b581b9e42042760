// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Reports end to end, as the report tests look at them: the real koopinv binary renders reports
/// from a real run database in a temporary directory, and the files are read as a reader would
/// see them. The paper report (PaperReport) is rendered once per test process by
/// `koopinv run paper --db F --out D`; ctest runs each test in a process of its own, so the tests
/// that need it are few and check much each. Needs KOOPINV_BINARY defined.

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonObject>
#include <QList>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>

#include "tests/support/koopinv_process.h"
#include "tests/support/qt_print.h"

namespace koopinv::testing::report_cli {

inline constexpr double kPi = std::numbers::pi;

inline QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

/// Everything in `dir`, files and folders.
inline QStringList entriesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden, QDir::Name);
}

// --- the stored data -----------------------------------------------------------------------

/// The series of a run as `koopinv runs export ID` gives them (CSV: case,t,y_d,u,y,y_clean).
inline std::map<QString, std::map<QString, std::vector<double>>> exportedSeries(const QString& dir, const QString& db, std::int64_t id) {
  const Outcome exported = koopinvIn(dir, {QStringLiteral("runs"), QStringLiteral("export"), QString::number(id), QStringLiteral("--db"), db});
  EXPECT_EQ(exported.exitCode, 0) << exported.err.toStdString();
  std::map<QString, std::map<QString, std::vector<double>>> cases;
  const QList<QByteArray> lines = exported.out.split('\n');
  if (lines.isEmpty()) return cases;
  const QList<QByteArray> header = lines[0].trimmed().split(',');
  EXPECT_EQ(header.value(0), QByteArray("case")) << lines[0].toStdString();
  for (qsizetype i = 1; i < lines.size(); ++i) {
    const QList<QByteArray> cells = lines[i].trimmed().split(',');
    if (cells.size() != header.size()) continue;
    auto& series = cases[QString::fromUtf8(cells[0])];
    for (qsizetype c = 1; c < cells.size(); ++c) series[QString::fromUtf8(header[c])].push_back(cells[c].toDouble());
  }
  return cases;
}

// =============================================================================================
// The paper report: `koopinv run paper --db F --out D`, once per test process.

class PaperReport : public ::testing::Test {
 protected:
  struct Shared {
    QTemporaryDir dir;
    Outcome run;
    std::vector<std::int64_t> ids;  ///< as `runs list --json` gives them, oldest first
    std::map<std::int64_t, QString> study;
    QString db, out, report;  ///< report: the report folder D/paper-<first id>
  };
  inline static std::unique_ptr<Shared> shared_;

  static void SetUpTestSuite() {
    shared_ = std::make_unique<Shared>();
    Shared& s = *shared_;
    ASSERT_TRUE(s.dir.isValid());
    s.db = s.dir.filePath(QStringLiteral("F.sqlite"));
    s.out = s.dir.filePath(QStringLiteral("D"));
    s.run = koopinvIn(s.dir.path(), {QStringLiteral("run"), QStringLiteral("paper"), QStringLiteral("--db"), s.db, QStringLiteral("--out"), s.out});
    const Outcome list = koopinvIn(s.dir.path(), {QStringLiteral("runs"), QStringLiteral("list"), QStringLiteral("--json"), QStringLiteral("--db"), s.db});
    for (const QJsonValue& run : jsonObject(list.out)[QStringLiteral("runs")].toArray()) {
      const std::int64_t id = run[QStringLiteral("run_id")].toInteger(-1);
      s.ids.push_back(id);
      s.study[id] = run[QStringLiteral("study")].toString();
    }
    std::sort(s.ids.begin(), s.ids.end());
    if (!s.ids.empty()) s.report = QDir(s.out).filePath(QStringLiteral("paper-%1").arg(s.ids.front()));
  }
  static void TearDownTestSuite() { shared_.reset(); }

  void SetUp() override {
    ASSERT_EQ(s().run.exitCode, 0) << s().run.err.toStdString();
    ASSERT_EQ(s().ids.size(), 3u) << "koopinv run paper stores paper-nominal, paper-disturbed and paper-monte-carlo";
  }
  static const Shared& s() { return *shared_; }
  static QString reportFile(const QString& name) { return QDir(s().report).filePath(name); }
  static std::int64_t idOf(const QString& study) {
    for (const auto& [id, name] : s().study)
      if (name == study) return id;
    ADD_FAILURE() << "no run of " << study.toStdString();
    return -1;
  }
};

}  // namespace koopinv::testing::report_cli
