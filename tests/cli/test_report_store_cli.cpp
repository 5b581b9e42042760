// SPDX-License-Identifier: GPL-3.0-or-later
// Reports end to end, drawn from what is stored: the same runs give byte-identical files dated
// by the stored runs, in any time zone; and the database changed behind koopinv's back with
// SQLite's own C API shows in the figure, which draws the stored series and recomputes nothing
// (report_cli.h).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <QDateTime>
#include <QDir>
#include <QImage>
#include <QJsonArray>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/cli/report_cli.h"
#include "tests/cli/tracking_figure_pixels.h"
#include "tests/support/images.h"
#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/raw_sqlite_file.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

namespace koopinv::testing::report_cli {
namespace {

QStringList idArguments(const std::vector<std::int64_t>& ids) {
  QStringList words;
  for (const std::int64_t id : ids) words << QString::number(id);
  return words;
}

/// finished_at of a stored run, from `koopinv runs show ID --json`, truncated to the second (a
/// PDF date has whole seconds).
QDateTime finishedAtTime(const QString& dir, const QString& db, std::int64_t id) {
  const Outcome shown = koopinvIn(dir, {QStringLiteral("runs"), QStringLiteral("show"), QString::number(id), QStringLiteral("--json"),
                                      QStringLiteral("--db"), db});
  EXPECT_EQ(shown.exitCode, 0) << shown.err.toStdString();
  const QString text = jsonObject(shown.out)[QStringLiteral("run")][QStringLiteral("finished_at")].toString();
  QDateTime finished = QDateTime::fromString(text, Qt::ISODateWithMs);
  EXPECT_TRUE(finished.isValid()) << text.toStdString();
  finished = finished.toUTC();
  return finished.addMSecs(-finished.time().msec());
}

QString finishedAt(const QString& dir, const QString& db, std::int64_t id) {
  return finishedAtTime(dir, db, id).toString(Qt::ISODate);
}

/// pdfinfo's CreationDate of `pdf` as an ISO 8601 UTC string (2026-12-12T12:53:32Z).
QString pdfCreationDate(const QString& pdf) {
  const QString text = pdfInfo(pdf)[QStringLiteral("CreationDate")];
  const QDateTime date = QDateTime::fromString(text, Qt::ISODate);
  EXPECT_TRUE(date.isValid()) << pdf.toStdString() << ": CreationDate '" << text.toStdString() << "'";
  return date.toUTC().toString(Qt::ISODate);
}

TEST_F(PaperReport, ReportRendersByteIdenticalFilesDatedByTheStoredRuns) {
  // `koopinv report` twice into two folders, and the report `run` rendered: the same bytes.
  // The second runs in another time zone (+05:30, a date field of another length): koopinv
  // works in UTC itself (Qt writes the PDF date in local time).
  QStringList arguments = QStringList{QStringLiteral("report")} + idArguments(s().ids) + QStringList{QStringLiteral("--db"), s().db};
  const Outcome a = koopinvIn(s().dir.path(), arguments + QStringList{QStringLiteral("--out"), QStringLiteral("A")});
  const Outcome b = koopinvIn(s().dir.path(), arguments + QStringList{QStringLiteral("--out"), QStringLiteral("B")},
                            {{QStringLiteral("TZ"), QStringLiteral("IST-5:30")}});
  ASSERT_EQ(a.exitCode, 0) << a.err.toStdString();
  ASSERT_EQ(b.exitCode, 0) << b.err.toStdString();
  const QString folder = QStringLiteral("paper-%1").arg(s().ids.front());
  const QString dirA = s().dir.filePath(QStringLiteral("A/") + folder), dirB = s().dir.filePath(QStringLiteral("B/") + folder);
  EXPECT_EQ(a.out.trimmed(), QStringLiteral("A/%1/report.pdf").arg(folder).toUtf8());
  const QStringList files = filesIn(dirA);
  ASSERT_GE(files.size(), 17);
  EXPECT_EQ(filesIn(dirB), files);
  EXPECT_EQ(filesIn(s().report), files);
  for (const QString& name : files) {
    const QByteArray bytes = readFile(QDir(dirA).filePath(name));
    EXPECT_TRUE(bytes == readFile(QDir(dirB).filePath(name))) << name.toStdString() << " differs between two reports";
    EXPECT_TRUE(bytes == readFile(QDir(s().report).filePath(name))) << name.toStdString() << " differs from the report of `run`";
  }

  // The PDFs are dated by the newest run's finished time (runs show --json, to the second).
  QDateTime newestTime;
  for (const std::int64_t id : s().ids) newestTime = std::max(newestTime, finishedAtTime(s().dir.path(), s().db, id));
  ASSERT_TRUE(newestTime.isValid());
  const QString newest = newestTime.toString(Qt::ISODate);
  for (const QString& name : files) {
    if (!name.endsWith(QStringLiteral(".pdf"))) continue;
    EXPECT_EQ(pdfCreationDate(QDir(dirA).filePath(name)), newest) << name.toStdString();
  }

  // A report of one run carries that run's finished time.
  const std::int64_t disturbed = idOf(QStringLiteral("paper-disturbed"));
  const Outcome one = koopinvIn(s().dir.path(), {QStringLiteral("report"), QString::number(disturbed), QStringLiteral("--format"),
                                               QStringLiteral("pdf"), QStringLiteral("--db"), s().db, QStringLiteral("--out"), QStringLiteral("C")});
  ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
  const QString single = s().dir.filePath(QStringLiteral("C/paper-disturbed-%1/report.pdf").arg(disturbed));
  EXPECT_EQ(pdfCreationDate(single), finishedAt(s().dir.path(), s().db, disturbed));
}

// =============================================================================================
// A report never recomputes: change the stored series, and the figure follows.

TEST(ReportFromStore, FigureShowsTheStoredSeriesNotARecomputedOne) {
  QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--db"), db,
                                           QStringLiteral("--no-report"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
  ASSERT_EQ(ids.size(), 1u);
  const std::int64_t id = ids.front();
  EXPECT_EQ(entriesIn(dir.path()), QStringList{QStringLiteral("F.sqlite")}) << "--no-report rendered something";
  const QStringList report{QStringLiteral("report"), QString::number(id), QStringLiteral("--db"), db, QStringLiteral("--format"), QStringLiteral("png")};
  const Outcome before = koopinvIn(dir.path(), report + QStringList{QStringLiteral("--out"), QStringLiteral("before")});
  ASSERT_EQ(before.exitCode, 0) << before.err.toStdString();

  // Behind koopinv's back: the stored y_d becomes a copy of the stored input u (another
  // sinusoid: half the amplitude, another phase), and the measured y becomes zeros.
  std::vector<double> t, u;
  {
    koopinv::testing::RawFile raw(db);
    t = raw.series(id, QStringLiteral("default"), "t");
    u = raw.series(id, QStringLiteral("default"), "u");
    ASSERT_GT(t.size(), 1000u);
    ASSERT_EQ(u.size(), t.size());
    const std::int64_t count = static_cast<std::int64_t>(t.size());
    EXPECT_EQ(raw.integer("UPDATE series SET data = (SELECT s.data FROM series s WHERE s.case_id = series.case_id AND s.name = 'u') "
                          "WHERE name = 'y_d' AND case_id IN (SELECT id FROM cases WHERE run_id = ?1) RETURNING count", id),
              count);
    EXPECT_EQ(raw.integer("UPDATE series SET data = zeroblob(8 * count) WHERE name = 'y' AND "
                          "case_id IN (SELECT id FROM cases WHERE run_id = ?1) RETURNING count", id),
              count);
  }
  const Outcome after = koopinvIn(dir.path(), report + QStringList{QStringLiteral("--out"), QStringLiteral("after")});
  ASSERT_EQ(after.exitCode, 0) << after.err.toStdString();

  const QString folder = QStringLiteral("paper-disturbed-%1/").arg(id);
  const QImage trackingBefore = loadPng(dir.filePath(QStringLiteral("before/") + folder + QStringLiteral("fig1-tracking.png")));
  const QImage trackingAfter = loadPng(dir.filePath(QStringLiteral("after/") + folder + QStringLiteral("fig1-tracking.png")));
  ASSERT_EQ(trackingBefore.size(), QSize(1600, 1000));
  ASSERT_EQ(trackingAfter.size(), QSize(1600, 1000));
  EXPECT_GT(differingPixels(trackingBefore, trackingAfter), 20000) << "the figure does not show the changed series";

  // The dashed y_d curve where the stored values say: sin(0.1 t) before (tolerance as in
  // TrackingFigureDrawsTheDesiredOutputWhereTheDataSays), the stored u after. The references for
  // u are its extremes on [5, 60] s, left of the legend; the grid step is 0.01 s.
  {
    SCOPED_TRACE("before");
    expectCurveFollows(trackingBefore, 0.0, 100.0, [](double time) { return std::sin(0.1 * time); }, {5 * kPi, 15 * kPi},
                       {10 * kPi, 20 * kPi, 25 * kPi, 20.0, 40.0, 90.0}, 3.0);
  }
  {
    SCOPED_TRACE("after");
    const auto stored = [&](double time) {
      const auto k = static_cast<std::size_t>(std::lround(time / (t[1] - t[0])));
      return u[std::min(k, u.size() - 1)];
    };
    const auto first = std::find_if(t.begin(), t.end(), [](double time) { return time >= 5.0; }) - t.begin();
    const auto last = std::find_if(t.begin(), t.end(), [](double time) { return time >= 60.0; }) - t.begin();
    const auto low = std::min_element(u.begin() + first, u.begin() + last) - u.begin();
    const auto high = std::max_element(u.begin() + first, u.begin() + last) - u.begin();
    ASSERT_GT(u[static_cast<std::size_t>(high)] - u[static_cast<std::size_t>(low)], 0.5) << "u is not the sinusoid this test expects";
    expectCurveFollows(trackingAfter, 0.0, 100.0, stored, {t[static_cast<std::size_t>(low)], t[static_cast<std::size_t>(high)]},
                       {10 * kPi, 20 * kPi, 25 * kPi, 20.0, 40.0, 90.0}, 3.0);
  }

  // The measured y: before, a noisy band along the sinusoid over hundreds of rows; after, a
  // flat line: nearly all its pixels on a few rows (the rest is its sample in the legend).
  // Measured: 9% of the blue pixels in the fullest band of 7 rows before, 97% after.
  const auto blueRows = [](const QImage& image) {
    std::map<int, long> rows;
    long total = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if (isMeasuredBlue(image.pixel(x, y))) ++rows[y], ++total;
    long best = 0;  // the most blue pixels in any band of 7 rows
    for (const auto& [row, count] : rows) {
      long band = 0;
      for (int r = row; r < row + 7; ++r) band += rows.count(r) ? rows.at(r) : 0;
      best = std::max(best, band);
    }
    return std::pair<double, long>{total ? double(best) / total : 0.0, total};
  };
  const auto [bandBefore, totalBefore] = blueRows(trackingBefore);
  const auto [bandAfter, totalAfter] = blueRows(trackingAfter);
  EXPECT_GT(totalBefore, 5000);
  EXPECT_GT(totalAfter, 1000);
  EXPECT_LT(bandBefore, 0.3) << "y was drawn flat before the change";
  EXPECT_GT(bandAfter, 0.8) << "y = 0 stored, but the figure does not draw it flat";

  // The figure's sidecar records the plotted y_d: the stored values (now u), bit for bit.
  {
    const QJsonObject sidecar = jsonObject(readFile(dir.filePath(QStringLiteral("after/") + folder + QStringLiteral("fig1-tracking.json"))));
    bool found = false;
    for (const QJsonValue& series : sidecar[QStringLiteral("series")].toArray()) {
      if (!series[QStringLiteral("name")].toString().endsWith(QStringLiteral("y_d"))) continue;
      found = true;
      const std::vector<double> values = sidecarValues(series.toObject());
      ASSERT_EQ(values.size(), u.size());
      for (std::size_t i = 0; i < u.size(); ++i) ASSERT_EQ(values[i], u[i]) << "sample " << i;
    }
    EXPECT_TRUE(found) << "no y_d series in the sidecar of fig1-tracking";
  }

  // K and the singular values were not touched: the identification figure is the same file.
  const QStringList names = filesIn(dir.filePath(QStringLiteral("before/") + folder));
  EXPECT_EQ(filesIn(dir.filePath(QStringLiteral("after/") + folder)), names);
  for (const QString& name : names) {
    if (!name.endsWith(QStringLiteral("-identification.png"))) continue;
    EXPECT_TRUE(readFile(dir.filePath(QStringLiteral("before/") + folder + name)) == readFile(dir.filePath(QStringLiteral("after/") + folder + name)))
        << name.toStdString();
  }
}

}  // namespace
}  // namespace koopinv::testing::report_cli
