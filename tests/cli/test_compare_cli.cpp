// SPDX-License-Identifier: GPL-3.0-or-later
// koopinv compare end to end: the real binary on real reports of a real run (paper-disturbed),
// in a temporary directory. A report whose data differs is made as a user's change would make
// it: the stored series is edited with SQLite's own C API, then `koopinv report` draws it again.
// A report whose rendering alone differs is drawn with a fontconfig that switches off the
// antialiasing of text, as another machine's settings would.
//
// ctest runs each test in a process of its own: the reports are made lazily, only those a test
// needs (a run and its report take about 1.7 s, another report about 1.2 s).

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

namespace {

struct Outcome {
  int exitCode = -1;
  QByteArray out, err;
};

/// koopinv as a user runs it: no display, no QT_QPA_PLATFORM, in `dir`, KOOPINV_DB inside it.
Outcome koopinv(const QString& dir, const QStringList& arguments, const std::map<QString, QString>& more = {}) {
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

QJsonObject parseObject(const QByteArray& bytes) {
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(bytes, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << ": " << bytes.left(300).toStdString();
  return document.object();
}

QByteArray readFile(const QString& path) {
  QFile file(path);
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path.toStdString();
  return file.readAll();
}

void writeFile(const QString& path, const QByteArray& bytes) {
  QDir().mkpath(QFileInfo(path).absolutePath());
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
  ASSERT_EQ(file.write(bytes), bytes.size());
}

void copyTree(const QString& from, const QString& to) {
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

Reports& reports() {
  static Reports r;
  return r;
}

Outcome compare(const QStringList& arguments) {
  return koopinv(reports().dir.path(), QStringList{QStringLiteral("compare")} + arguments);
}

QJsonObject compareJson(const QStringList& arguments, int expectedExit) {
  const Outcome outcome = compare(arguments + QStringList{QStringLiteral("--json")});
  EXPECT_EQ(outcome.exitCode, expectedExit) << outcome.out.left(2000).toStdString() << outcome.err.toStdString();
  return parseObject(outcome.out);
}

/// The entry of `path` in compare's JSON.
QJsonObject figure(const QJsonObject& result, const QString& path) {
  for (const QJsonValue& f : result[QStringLiteral("figures")].toArray())
    if (f[QStringLiteral("path")].toString() == path) return f.toObject();
  ADD_FAILURE() << "no figure " << path.toStdString();
  return {};
}

QString in(const QString& folder, const char* file) { return QDir(folder).filePath(QString::fromLatin1(file)); }

// --- equal ------------------------------------------------------------------------------------

TEST(Compare, IdenticalPngPdfAndDirectoriesCompareEqual) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QString again = r.redrawn(QStringLiteral("again"));  // the same run drawn again

  const Outcome png = compare({in(ref, "fig1-tracking.png"), in(again, "fig1-tracking.png"), QStringLiteral("--out"), r.path(QStringLiteral("c-png"))});
  EXPECT_EQ(png.exitCode, 0) << png.out.toStdString() << png.err.toStdString();
  EXPECT_TRUE(png.out.contains("identical         fig1-tracking.png")) << png.out.toStdString();

  const QJsonObject pdf = compareJson({in(ref, "report.pdf"), in(again, "report.pdf"), QStringLiteral("--out"), r.path(QStringLiteral("c-pdf"))}, 0);
  const QJsonObject report = figure(pdf, QStringLiteral("report.pdf"));
  EXPECT_EQ(report[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(report[QStringLiteral("kind")].toString(), QStringLiteral("pdf"));
  EXPECT_GE(report[QStringLiteral("pages")].toArray().size(), 4);
  for (const QJsonValue& page : report[QStringLiteral("pages")].toArray()) {
    EXPECT_EQ(page[QStringLiteral("rms")].toDouble(-1), 0.0);
    // A page of A4 (595.28 x 841.89 pt) at 100 dpi.
    EXPECT_EQ(page[QStringLiteral("new_size")].toArray(), (QJsonArray{826, 1169})) << page.toObject().keys().join(',').toStdString();
  }

  const QJsonObject dirs = compareJson({ref, again, QStringLiteral("--out"), r.path(QStringLiteral("c-dir"))}, 0);
  EXPECT_FALSE(dirs[QStringLiteral("differs")].toBool(true));
  const QJsonArray figures = dirs[QStringLiteral("figures")].toArray();
  EXPECT_EQ(figures.size(), 9);  // four figures (tracking, error, identification, input) as PNG and PDF, and report.pdf
  for (const QJsonValue& f : figures) {
    EXPECT_EQ(f[QStringLiteral("status")].toString(), QStringLiteral("identical")) << f[QStringLiteral("path")].toString().toStdString();
    if (f[QStringLiteral("path")].toString() != QStringLiteral("report.pdf")) {
      EXPECT_EQ(f[QStringLiteral("data")][QStringLiteral("verdict")].toString(), QStringLiteral("identical"));
    }
  }
  EXPECT_TRUE(dirs[QStringLiteral("missing")].toArray().isEmpty());
  EXPECT_TRUE(dirs[QStringLiteral("ignored")].toArray().isEmpty());
  // No pixel differs, so no diff image.
  EXPECT_EQ(QDir(r.path(QStringLiteral("c-dir"))).entryList(QDir::Files), QStringList{QStringLiteral("index.html")});
}

// --- data and pixels --------------------------------------------------------------------------

TEST(Compare, ASeriesChangedByASmallAmountIsCaughtByTheDataAndThePixelChecks) {
  Reports& r = reports();
  const QString out = r.path(QStringLiteral("c-changed"));
  const QJsonObject result = compareJson({r.reference(), r.changed(), QStringLiteral("--out"), out}, 1);
  EXPECT_TRUE(result[QStringLiteral("differs")].toBool());

  const QJsonObject tracking = figure(result, QStringLiteral("fig1-tracking.png"));
  EXPECT_EQ(tracking[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  const QJsonObject data = tracking[QStringLiteral("data")].toObject();
  EXPECT_EQ(data[QStringLiteral("verdict")].toString(), QStringLiteral("differs"));
  const QJsonArray differences = data[QStringLiteral("differences")].toArray();
  ASSERT_EQ(differences.size(), 1);  // y_d only: t, y and C x are the same
  const QJsonObject yd = differences[0].toObject();
  EXPECT_EQ(yd[QStringLiteral("name")].toString(), QStringLiteral("default: y_d"));
  EXPECT_EQ(yd[QStringLiteral("index")].toInt(), 7000);
  EXPECT_DOUBLE_EQ(yd[QStringLiteral("t")].toDouble(), kBumpTime);
  EXPECT_NEAR(yd[QStringLiteral("max_abs_difference")].toDouble(), kBump, 1e-12);
  // The pixels: beyond the tolerance, where the bump is (t = 70 s lies right of the middle).
  const QJsonObject page = tracking[QStringLiteral("pages")].toArray()[0].toObject();
  EXPECT_GT(page[QStringLiteral("rms")].toDouble(), result[QStringLiteral("tolerance")].toDouble());
  EXPECT_FALSE(page[QStringLiteral("within_tolerance")].toBool(true));
  const QJsonArray region = page[QStringLiteral("changed_region")].toArray();
  ASSERT_EQ(region.size(), 4);
  EXPECT_GT(region[0].toInt(), 800);
  EXPECT_LT(region[0].toInt() + region[2].toInt(), 1600);
  EXPECT_LT(region[2].toInt(), 600);
  EXPECT_TRUE(QFileInfo::exists(page[QStringLiteral("diff_image")].toString()));
  EXPECT_EQ(page[QStringLiteral("diff_image")].toString(), QDir(out).filePath(QStringLiteral("fig1-tracking.png-diff.png")));
  EXPECT_EQ(QImage(page[QStringLiteral("diff_image")].toString()).size(), QSize(1600, 1000));

  // The error figure shows both errors changed; the identification figure is untouched.
  const QJsonObject error = figure(result, QStringLiteral("fig2-error.pdf"));
  EXPECT_EQ(error[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  EXPECT_EQ(error[QStringLiteral("data")][QStringLiteral("differences")].toArray().size(), 2);
  EXPECT_GT(error[QStringLiteral("pages")][0][QStringLiteral("rms")].toDouble(), result[QStringLiteral("tolerance")].toDouble());
  EXPECT_EQ(figure(result, QStringLiteral("fig3-identification.png"))[QStringLiteral("status")].toString(), QStringLiteral("identical"));

  // In words: the series, its largest difference, where.
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), in(r.changed(), "fig1-tracking.png"), QStringLiteral("--out"), out + QStringLiteral("-text")});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("differs           fig1-tracking.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("\"default: y_d\": max |a - b| = 0.05")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("at index 7000 (t = 70)")) << text.out.toStdString();
}

TEST(Compare, AChangeTooSmallForAnyPixelIsCaughtByTheDataCheckAlone) {
  Reports& r = reports();
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.tiny(), "fig1-tracking.png"),
                                          QStringLiteral("--out"), r.path(QStringLiteral("c-tiny"))}, 1);
  const QJsonObject f = figure(result, QStringLiteral("fig1-tracking.png"));
  EXPECT_EQ(f[QStringLiteral("pages")][0][QStringLiteral("differing_pixels")].toInt(-1), 0);
  EXPECT_EQ(f[QStringLiteral("problems")].toArray(), QJsonArray{QStringLiteral("data differs")});
  const QJsonObject d = f[QStringLiteral("data")][QStringLiteral("differences")][0].toObject();
  EXPECT_EQ(d[QStringLiteral("index")].toInt(), 5000);
  EXPECT_EQ(d[QStringLiteral("differing_values")].toInt(), 1);
  EXPECT_NEAR(d[QStringLiteral("max_abs_difference")].toDouble(), 1e-9, 1e-15);
  // A stated data tolerance above it passes.
  const QJsonObject loose = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.tiny(), "fig1-tracking.png"),
                                         QStringLiteral("--data-tolerance"), QStringLiteral("1e-6"), QStringLiteral("--out"),
                                         r.path(QStringLiteral("c-tiny2"))}, 0);
  EXPECT_EQ(figure(loose, QStringLiteral("fig1-tracking.png"))[QStringLiteral("data")][QStringLiteral("verdict")].toString(),
            QStringLiteral("within tolerance"));
}

TEST(Compare, AFigureWhoseTextAloneChangedSaysOnlyTextChanged) {
  Reports& r = reports();
  // The study renamed: the title and caption change, the data and the software do not.
  const Outcome retitled = compare({in(r.reference(), "fig1-tracking.png"), in(r.retitled(), "fig1-tracking.png"),
                                    QStringLiteral("--out"), r.path(QStringLiteral("c-retitled"))});
  EXPECT_TRUE(retitled.out.contains("data identical (4 series, every hash equal)")) << retitled.out.toStdString();
  EXPECT_TRUE(retitled.out.contains("only text changed (the title or caption: the sidecars differ in runs")) << retitled.out.toStdString();
  EXPECT_FALSE(retitled.out.contains("rendering alone")) << retitled.out.toStdString();
  EXPECT_TRUE(retitled.out.contains("note: runs:")) << retitled.out.toStdString();
  // Text drawn otherwise (another machine's fontconfig), the sidecars the same: not "only text".
  const Outcome aliased = compare({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                   QStringLiteral("--out"), r.path(QStringLiteral("c-aliased-text"))});
  EXPECT_FALSE(aliased.out.contains("only text changed")) << aliased.out.toStdString();
  EXPECT_TRUE(aliased.out.contains("rendering alone")) << aliased.out.toStdString();
}

TEST(Compare, AChangeOfTheRenderingAloneHasIdenticalDataAndAPixelDifference) {
  Reports& r = reports();
  // Text drawn without antialiasing (another machine's fontconfig): the numbers are the same.
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                QStringLiteral("--out"), r.path(QStringLiteral("c-aliased"))});
  EXPECT_EQ(text.exitCode, 1) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("data identical (4 series, every hash equal)")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("the plotted numbers are the same: the pixels changed in the rendering alone")) << text.out.toStdString();
  // Measured for the calibration (reports/compare/figure_comparison.h): text antialiasing off is far above it.
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), in(r.textAliased(), "fig1-tracking.png"),
                                          QStringLiteral("--out"), r.path(QStringLiteral("c-aliased"))}, 1);
  const QJsonObject f = figure(result, QStringLiteral("fig1-tracking.png"));
  const double rms = f[QStringLiteral("pages")][0][QStringLiteral("rms")].toDouble();
  std::cout << "text antialiasing off, Figure 1: RMS " << rms << "\n";
  EXPECT_GT(rms, 2.0 * result[QStringLiteral("tolerance")].toDouble());
  EXPECT_EQ(f[QStringLiteral("data")][QStringLiteral("verdict")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(f[QStringLiteral("problems")].toArray().size(), 1);

  // With another renderer named in the sidecar, the note says which.
  const QString other = r.path(QStringLiteral("other-renderer"));
  QDir().mkpath(other);
  writeFile(QDir(other).filePath(QStringLiteral("fig1-tracking.png")), readFile(in(r.textAliased(), "fig1-tracking.png")));
  QJsonObject sidecar = parseObject(readFile(in(r.textAliased(), "fig1-tracking.json")));
  sidecar[QStringLiteral("renderer")] = QStringLiteral("koopinv 9.9.9 (elsewhere)");
  writeFile(QDir(other).filePath(QStringLiteral("fig1-tracking.json")), QJsonDocument(sidecar).toJson());
  const Outcome noted = compare({in(r.reference(), "fig1-tracking.png"), QDir(other).filePath(QStringLiteral("fig1-tracking.png")),
                                 QStringLiteral("--tolerance"), QStringLiteral("25"), QStringLiteral("--out"), r.path(QStringLiteral("c-noted"))});
  EXPECT_EQ(noted.exitCode, 0) << noted.out.toStdString();
  EXPECT_TRUE(noted.out.contains("within tolerance  fig1-tracking.png")) << noted.out.toStdString();
  EXPECT_TRUE(noted.out.contains("data identical")) << noted.out.toStdString();
  EXPECT_TRUE(QRegularExpression(QStringLiteral("note: renderer: \"koopinv [^\"]+\" -> \"koopinv 9.9.9 \\(elsewhere\\)\""))
                  .match(QString::fromUtf8(noted.out))
                  .hasMatch())
      << noted.out.toStdString();
}

// --- sizes, bad input -------------------------------------------------------------------------

TEST(Compare, AFigureWhoseSizeChangedDiffers) {
  Reports& r = reports();
  const QString smaller = r.path(QStringLiteral("small/fig1-tracking.png"));
  QDir().mkpath(QFileInfo(smaller).absolutePath());
  ASSERT_TRUE(QImage(in(r.reference(), "fig1-tracking.png")).scaled(1600, 900).save(smaller));
  const Outcome text = compare({in(r.reference(), "fig1-tracking.png"), smaller, QStringLiteral("--out"), r.path(QStringLiteral("c-size"))});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("size 1600 x 1000 -> 1600 x 900: not compared pixel by pixel")) << text.out.toStdString();
  const QJsonObject result = compareJson({in(r.reference(), "fig1-tracking.png"), smaller, QStringLiteral("--out"), r.path(QStringLiteral("c-size"))}, 1);
  const QJsonObject page = figure(result, QStringLiteral("fig1-tracking.png"))[QStringLiteral("pages")][0].toObject();
  EXPECT_TRUE(page[QStringLiteral("rms")].isNull());
  EXPECT_EQ(page[QStringLiteral("new_size")].toArray(), (QJsonArray{1600, 900}));
  EXPECT_TRUE(page[QStringLiteral("diff_image")].isNull());
}

TEST(Compare, BadInputIsNamedAndExitsTwoWritingNothing) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QByteArray png = readFile(in(ref, "fig1-tracking.png"));
  const QString cut = r.path(QStringLiteral("bad/cut.png")), text = r.path(QStringLiteral("bad/notes.txt"));
  writeFile(cut, png.left(png.size() / 2));
  writeFile(text, "not a figure\n");
  const QString out = r.path(QStringLiteral("c-bad"));
  const auto expectError = [&](const QStringList& arguments, const QString& message) {
    const Outcome o = compare(arguments + QStringList{QStringLiteral("--out"), out});
    EXPECT_EQ(o.exitCode, 2) << arguments.join(' ').toStdString() << "\n" << o.out.toStdString();
    EXPECT_TRUE(o.err.startsWith(("koopinv: error: " + message).toUtf8())) << o.err.toStdString() << "\nexpected: " << message.toStdString();
    EXPECT_TRUE(o.out.isEmpty()) << o.out.toStdString();
  };
  expectError({in(ref, "fig1-tracking.png"), cut},
              QStringLiteral("%1: truncated PNG: the file ends at byte %2, inside the IDAT chunk").arg(cut).arg(png.size() / 2));
  expectError({text, in(ref, "fig1-tracking.png")},
              QStringLiteral("%1: not a PNG or PDF file (expected a figure: a PNG image or a PDF)").arg(text));
  expectError({ref, r.path(QStringLiteral("no-such-dir"))}, QStringLiteral("%1: no such file or directory").arg(r.path(QStringLiteral("no-such-dir"))));
  expectError({in(ref, "fig1-tracking.png"), ref},
              QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file (%1) and a directory (%2)")
                  .arg(in(ref, "fig1-tracking.png"), ref));
  expectError({in(ref, "fig1-tracking.png"), in(ref, "fig1-tracking.pdf")},
              QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got a PNG file"));
  expectError({ref, ref, QStringLiteral("--tolerance"), QStringLiteral("-1")},
              QStringLiteral("--tolerance: expected a non-negative number (an RMS on 0-255 pixel values), got '-1'"));
  expectError({ref, ref, QStringLiteral("--tolerance"), QStringLiteral("abc")},
              QStringLiteral("--tolerance: expected a non-negative number (an RMS on 0-255 pixel values), got 'abc'"));
  expectError({ref}, QStringLiteral("compare: expected REF and NEW (two PNG files, two PDF files or two directories), got 1 argument(s)"));

  const Outcome into = compare({ref, r.path(QStringLiteral("bad")), QStringLiteral("--out"), ref + QStringLiteral("/")});
  EXPECT_EQ(into.exitCode, 2);
  EXPECT_TRUE(into.err.startsWith(QStringLiteral("koopinv: error: --out: expected a folder other than REF and NEW, got '%1/'").arg(ref).toUtf8()))
      << into.err.toStdString();

  // A bad file inside a directory: named, and nothing written (no summary page, no diff image).
  const QString broken = r.path(QStringLiteral("broken"));
  copyTree(ref, broken);
  writeFile(QDir(broken).filePath(QStringLiteral("fig2-error.png")), png.left(1000));
  writeFile(QDir(broken).filePath(QStringLiteral("fig1-tracking.json")), "{\"series\": 3}");
  const Outcome o = compare({ref, broken, QStringLiteral("--out"), out});
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_TRUE(o.err.contains("broken/fig1-tracking.json: not a koopinv figure sidecar (expected a \"series\" array)") ||
              o.err.contains("broken/fig2-error.png: truncated PNG"))
      << o.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(out)) << "bad input wrote " << out.toStdString();
}

// --- directories ------------------------------------------------------------------------------

TEST(Compare, MissingAndExtraFilesInDirectoriesAreDifferences) {
  Reports& r = reports();
  const QString ref = r.reference();
  const QString next = r.path(QStringLiteral("next"));
  copyTree(ref, next);
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.png")));
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.pdf")));
  QFile::remove(QDir(next).filePath(QStringLiteral("fig3-identification.json")));
  writeFile(QDir(next).filePath(QStringLiteral("extra/fig9-new.png")), readFile(in(ref, "fig1-tracking.png")));
  writeFile(QDir(next).filePath(QStringLiteral("notes.txt")), "a file that is not a figure\n");
  writeFile(QDir(next).filePath(QStringLiteral("stray.json")), "{}");  // no figure of that stem: ignored

  const Outcome text = compare({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))});
  EXPECT_EQ(text.exitCode, 1);
  EXPECT_TRUE(text.out.contains("missing in NEW    fig3-identification.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("extra in NEW      extra/fig9-new.png")) << text.out.toStdString();
  EXPECT_TRUE(text.out.contains("ignored: notes.txt (NEW only), stray.json (NEW only)")) << text.out.toStdString();

  const QJsonObject result = compareJson({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))}, 1);
  EXPECT_EQ(result[QStringLiteral("missing")].toArray(),
            (QJsonArray{QStringLiteral("fig3-identification.json"), QStringLiteral("fig3-identification.pdf"), QStringLiteral("fig3-identification.png")}));
  EXPECT_EQ(result[QStringLiteral("extra")].toArray(), QJsonArray{QStringLiteral("extra/fig9-new.png")});
  EXPECT_EQ(figure(result, QStringLiteral("fig3-identification.pdf"))[QStringLiteral("status")].toString(), QStringLiteral("missing in NEW"));
  EXPECT_EQ(figure(result, QStringLiteral("extra/fig9-new.png"))[QStringLiteral("status")].toString(), QStringLiteral("extra in NEW"));
  EXPECT_EQ(figure(result, QStringLiteral("fig1-tracking.png"))[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  // Differences first.
  const QJsonArray figures = result[QStringLiteral("figures")].toArray();
  EXPECT_NE(figures.first()[QStringLiteral("status")].toString(), QStringLiteral("identical"));
  EXPECT_EQ(figures.last()[QStringLiteral("status")].toString(), QStringLiteral("identical"));

  // A sidecar missing beside a figure present on both sides is a difference of that figure.
  QFile::remove(QDir(next).filePath(QStringLiteral("fig2-error.json")));
  const QJsonObject noSidecar = compareJson({ref, next, QStringLiteral("--out"), r.path(QStringLiteral("c-missing"))}, 1);
  const QJsonObject error = figure(noSidecar, QStringLiteral("fig2-error.png"));
  EXPECT_EQ(error[QStringLiteral("status")].toString(), QStringLiteral("differs"));
  EXPECT_TRUE(error[QStringLiteral("problems")][0].toString().startsWith(QStringLiteral("no sidecar beside the new figure")));
}

/// Every file under `root` with its modification time.
std::map<QString, QDateTime> modified(const QString& root) {
  std::map<QString, QDateTime> times;
  QDirIterator it(root, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString path = it.next();
    times[QDir(root).relativeFilePath(path)] = QFileInfo(path).lastModified();
  }
  return times;
}

TEST(Compare, UpdateReplacesExactlyTheDifferingReferences) {
  Reports& r = reports();
  const QString refs = r.path(QStringLiteral("refs"));
  copyTree(r.reference(), refs);
  writeFile(QDir(refs).filePath(QStringLiteral("old-only.png")), readFile(in(r.reference(), "fig1-tracking.png")));
  const QString next = r.path(QStringLiteral("next-update"));
  copyTree(r.changed(), next);
  writeFile(QDir(next).filePath(QStringLiteral("sub/added.png")), readFile(in(r.reference(), "fig3-identification.png")));
  // Age every reference, so that a file written by --update is told by its time.
  const QDateTime old(QDate(2020, 1, 1), QTime(0, 0), Qt::UTC);
  for (const auto& [path, time] : modified(refs)) {
    QFile file(QDir(refs).filePath(path));
    ASSERT_TRUE(file.open(QIODevice::ReadWrite));
    ASSERT_TRUE(file.setFileTime(old, QFileDevice::FileModificationTime));
  }

  const Outcome update = compare({QStringLiteral("--update"), refs, next});
  EXPECT_EQ(update.exitCode, 0) << update.out.toStdString() << update.err.toStdString();
  EXPECT_TRUE(update.out.contains(QStringLiteral("replacing %1 by %2").arg(QDir(refs).filePath(QStringLiteral("fig1-tracking.png")),
                                                                            QDir(next).filePath(QStringLiteral("fig1-tracking.png"))).toUtf8()))
      << update.out.toStdString();
  EXPECT_TRUE(update.out.contains(QStringLiteral("and its sidecar %1").arg(QDir(refs).filePath(QStringLiteral("fig1-tracking.json"))).toUtf8()));
  EXPECT_TRUE(update.out.contains(QStringLiteral("adding %1").arg(QDir(refs).filePath(QStringLiteral("sub/added.png"))).toUtf8()));
  EXPECT_TRUE(update.out.contains(QStringLiteral("keeping %1: missing in NEW (not deleted)").arg(QDir(refs).filePath(QStringLiteral("old-only.png"))).toUtf8()));

  // Rewritten: the figures whose data or pixels changed, their sidecars, and the added figure;
  // report.pdf (its figure pages differ). Untouched: the identification figure and its sidecar.
  std::set<QString> rewritten;
  for (const auto& [path, time] : modified(refs))
    if (time != old) rewritten.insert(path);
  const std::set<QString> expected{QStringLiteral("fig1-tracking.png"), QStringLiteral("fig1-tracking.pdf"), QStringLiteral("fig1-tracking.json"),
                                   QStringLiteral("fig2-error.png"), QStringLiteral("fig2-error.pdf"), QStringLiteral("fig2-error.json"),
                                   QStringLiteral("report.pdf"), QStringLiteral("sub/added.png")};
  EXPECT_EQ(rewritten, expected);
  for (const QString& path : expected)
    EXPECT_EQ(readFile(QDir(refs).filePath(path)), readFile(QDir(next).filePath(path))) << path.toStdString();
  EXPECT_TRUE(QFileInfo::exists(QDir(refs).filePath(QStringLiteral("old-only.png"))));
  EXPECT_FALSE(QFileInfo::exists(QDir(refs).filePath(QStringLiteral("koopinv-compare")))) << "--update writes no summary";

  // Now only the kept reference differs.
  const QJsonObject after = compareJson({refs, next, QStringLiteral("--out"), r.path(QStringLiteral("c-after"))}, 1);
  EXPECT_EQ(after[QStringLiteral("missing")].toArray(), QJsonArray{QStringLiteral("old-only.png")});
  EXPECT_TRUE(after[QStringLiteral("extra")].toArray().isEmpty());
  for (const QJsonValue& f : after[QStringLiteral("figures")].toArray())
    if (f[QStringLiteral("path")].toString() != QStringLiteral("old-only.png")) {
      EXPECT_EQ(f[QStringLiteral("status")].toString(), QStringLiteral("identical")) << f[QStringLiteral("path")].toString().toStdString();
    }

  // A single file, and a reference that does not exist yet.
  const QString fresh = r.path(QStringLiteral("fresh/fig1-tracking.png"));
  const Outcome add = compare({QStringLiteral("--update"), fresh, QDir(next).filePath(QStringLiteral("fig1-tracking.png"))});
  EXPECT_EQ(add.exitCode, 0) << add.err.toStdString();
  EXPECT_EQ(readFile(fresh), readFile(QDir(next).filePath(QStringLiteral("fig1-tracking.png"))));
  EXPECT_EQ(readFile(r.path(QStringLiteral("fresh/fig1-tracking.json"))), readFile(QDir(next).filePath(QStringLiteral("fig1-tracking.json"))));
}

// --- the summary page -------------------------------------------------------------------------

TEST(Compare, TheSummaryPageIsSelfContainedAndListsEveryPair) {
  Reports& r = reports();
  const QString out = r.path(QStringLiteral("c-summary"));
  const QJsonObject result = compareJson({r.reference(), r.changed(), QStringLiteral("--out"), out}, 1);
  const QString index = QDir(out).filePath(QStringLiteral("index.html"));
  EXPECT_EQ(result[QStringLiteral("summary")].toString(), index);
  const QString html = QString::fromUtf8(readFile(index));
  ASSERT_TRUE(html.startsWith(QStringLiteral("<!DOCTYPE html>")));
  EXPECT_TRUE(html.trimmed().endsWith(QStringLiteral("</html>")));
  // Self-contained: no URL to fetch, no script; every image inline.
  for (const char* outside : {"http:", "https:", "<script", "<link", "@import", "file:", "url("})
    EXPECT_FALSE(html.contains(QString::fromLatin1(outside))) << outside;
  const QRegularExpression sources(QStringLiteral("src=\"([^\"]{0,30})"));
  int images = 0;
  for (QRegularExpressionMatchIterator it = sources.globalMatch(html); it.hasNext(); ++images)
    EXPECT_TRUE(it.next().captured(1).startsWith(QStringLiteral("data:image/png;base64,")));
  // Every pair is listed, the differing first; a differing pair shows reference, new and diff.
  const QJsonArray figures = result[QStringLiteral("figures")].toArray();
  qsizetype last = -1;
  for (const QJsonValue& f : figures) {
    const QString row = QStringLiteral(">%1</a></td>").arg(f[QStringLiteral("path")].toString());
    const qsizetype at = html.indexOf(row);
    EXPECT_GT(at, last) << row.toStdString();
    last = at;
  }
  EXPECT_LT(html.indexOf(QStringLiteral(">fig1-tracking.png</a>")), html.indexOf(QStringLiteral(">fig3-identification.png</a>")));
  EXPECT_GE(images, 4 * 3 + 3);  // 4 differing figures x 3, report.pdf's differing pages, thumbnails
  EXPECT_TRUE(html.contains(QStringLiteral("&quot;default: y_d&quot;: max |a - b| = 0.05")));
  // The embedded diff image is the one written beside the page.
  const QByteArray diff = readFile(QDir(out).filePath(QStringLiteral("fig1-tracking.png-diff.png")));
  EXPECT_TRUE(html.contains(QString::fromLatin1(diff.toBase64())));
}

}  // namespace
