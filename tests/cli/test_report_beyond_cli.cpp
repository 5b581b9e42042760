// SPDX-License-Identifier: GPL-3.0-or-later
// Reports of the studies beyond the paper, end to end: the real koopinv binary runs a study into
// a real SQLite file in a temporary directory and renders its report; the files are read as a
// reader would (report.pdf through pdftotext, the figures' PNGs by their pixels, the sidecars'
// float64 values) and compared with what the database holds, read with SQLite's own C API. A
// value changed behind koopinv's back shows up in the report: it draws what is stored.
//
// The generalization study runs once per test process (GeneralizationReport::SetUpTestSuite,
// about 1 s of compute); ctest runs each test in a process of its own.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>

#include "tests/support/files.h"
#include "tests/support/images.h"
#include "tests/support/koopinv_process.h"
#include "tests/support/poppler.h"
#include "tests/support/qt_print.h"
#include "tests/support/raw_sqlite_file.h"
#include "tests/support/report_files.h"
#include "tests/support/run_ids.h"

namespace {

using koopinv::testing::distinctColours;
using koopinv::testing::fileBytes;
using koopinv::testing::figureStems;
using koopinv::testing::filesIn;
using koopinv::testing::inkFraction;
using koopinv::testing::jsonObject;
using koopinv::testing::koopinvIn;
using koopinv::testing::loadPng;
using koopinv::testing::Outcome;
using koopinv::testing::pageTexts;
using koopinv::testing::RawFile;
using koopinv::testing::runIds;
using koopinv::testing::sidecarSeries;
using koopinv::testing::TextLayout;

using Series = std::vector<std::pair<QString, std::vector<double>>>;

/// A study run into F.sqlite of a temporary folder with its report in D/ (koopinv run --json).
struct StoredStudy {
  QTemporaryDir dir;
  QString db;
  Outcome run;
  std::vector<std::int64_t> ids;  ///< as run --json lists them

  explicit StoredStudy(const QString& study) : db(dir.filePath(QStringLiteral("F.sqlite"))) {
    run = koopinvIn(dir.path(), {QStringLiteral("run"), study, QStringLiteral("--db"), db, QStringLiteral("--out"), QStringLiteral("D"),
                                 QStringLiteral("--json")});
    ids = runIds(jsonObject(run.out));
  }
  /// `koopinv report IDS` into out/, returning the report folder out/<name>-<first id>.
  QString report(const QString& out, const QString& name) const {
    QStringList arguments{QStringLiteral("report")};
    for (const std::int64_t id : ids) arguments << QString::number(id);
    const Outcome made = koopinvIn(dir.path(), arguments + QStringList{QStringLiteral("--db"), db, QStringLiteral("--out"), out});
    EXPECT_EQ(made.exitCode, 0) << made.err.toStdString();
    return dir.filePath(QStringLiteral("%1/%2-%3").arg(out, name).arg(ids.empty() ? -1 : ids.front()));
  }
};

/// The text of report.pdf in the order it was drawn (a table cell's lines in turn), its white
/// space collapsed: a cell wrapped over two lines reads as one phrase.
QString reportText(const QString& folder) {
  return pageTexts(QDir(folder).filePath(QStringLiteral("report.pdf")), TextLayout::drawn).join(QLatin1Char(' ')).simplified();
}

QJsonObject sidecar(const QString& folder, const QString& stem) {
  const std::optional<QByteArray> bytes = fileBytes(QDir(folder).filePath(stem + QStringLiteral(".json")));
  EXPECT_TRUE(bytes.has_value()) << stem.toStdString();
  return jsonObject(bytes.value_or(QByteArray()));
}

/// The stems of the figures of one kind (fig<k>-<kind>), in order.
QStringList stemsOf(const QString& folder, const QString& kind) {
  QStringList stems;
  for (const auto& f : figureStems(filesIn(folder), QStringLiteral(".png")))
    if (f.stem.section(QLatin1Char('-'), 1) == kind) stems << f.stem;
  return stems;
}

/// The case labels of a built-in study, in its order.
QStringList caseLabels(const QString& study) {
  const std::optional<QByteArray> bytes = fileBytes(QStringLiteral(KOOPINV_SOURCE_DIR "/assets/studies/%1.json").arg(study));
  EXPECT_TRUE(bytes.has_value()) << study.toStdString();
  QStringList labels;
  for (const QJsonValue& c : jsonObject(bytes.value_or(QByteArray()))[QStringLiteral("cases")].toArray())
    labels << c[QStringLiteral("label")].toString();
  return labels;
}

/// A stored metric of the entry `label` of run `id`.
double storedMetric(RawFile& raw, std::int64_t id, const QString& label, const QString& name) {
  return raw.real("SELECT m.value FROM metrics m JOIN cases c ON c.id = m.case_id WHERE c.run_id = ?1 AND c.label = ?2 AND m.name = ?3",
                  id, label, name);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// =============================================================================================
// The generalization study: test references, the two designs, ridge, the model-based floor.

class GeneralizationReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    study_ = std::make_unique<StoredStudy>(QStringLiteral("generalization"));
    if (study_->ids.size() == 1)
      folder_ = study_->dir.filePath(QStringLiteral("D/generalization-%1").arg(study_->ids.front()));
  }
  static void TearDownTestSuite() { study_.reset(); }
  void SetUp() override {
    ASSERT_EQ(study_->run.exitCode, 0) << study_->run.err.toStdString();
    ASSERT_EQ(study_->ids.size(), 1u);
  }
  static std::int64_t id() { return study_->ids.front(); }

  static std::unique_ptr<StoredStudy> study_;
  static QString folder_;
};
std::unique_ptr<StoredStudy> GeneralizationReport::study_;
QString GeneralizationReport::folder_;

TEST_F(GeneralizationReport, DrawsEveryTestReferenceAndCaseFromTheStoredRun) {
  // Per test reference a tracking and an error figure (3 references), the ridge trade-off of the
  // two ridge cases, the identification of the 7 identified cases (not the 2 model-based ones),
  // per test reference the inputs of every case: each as PNG, PDF and sidecar, numbered 1..18 in
  // that order.
  const QStringList files = filesIn(folder_);
  const auto pngs = figureStems(files, QStringLiteral(".png"));
  std::map<QString, int> kinds;
  for (std::size_t i = 0; i < pngs.size(); ++i) {
    EXPECT_EQ(pngs[i].number, static_cast<int>(i + 1)) << pngs[i].stem.toStdString();
    ++kinds[pngs[i].stem.section(QLatin1Char('-'), 1)];
    for (const char* suffix : {".pdf", ".json"})
      EXPECT_TRUE(files.contains(pngs[i].stem + QLatin1String(suffix))) << pngs[i].stem.toStdString() << suffix;
  }
  EXPECT_EQ(kinds, (std::map<QString, int>{{QStringLiteral("reference-tracking"), 3}, {QStringLiteral("reference-error"), 3},
                                           {QStringLiteral("regularisation"), 2}, {QStringLiteral("identification"), 7},
                                           {QStringLiteral("reference-input"), 3}}));
  EXPECT_TRUE(files.contains(QStringLiteral("report.pdf")));

  // The methods table: per case and reference the error beside the stable inverse's (the
  // floor); the causal inverse diverges, at the time stored.
  RawFile raw(study_->db);
  const QString text = reportText(folder_);
  EXPECT_TRUE(text.contains(QStringLiteral("Methods compared: generalization, run %1 (seed 1)").arg(id()))) << text.left(600).toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("(floor "))) << "no floor in the methods table";
  const double divergedAt = raw.real("SELECT diverged_at FROM cases WHERE run_id = ?1 AND label = ?2", id(), QStringLiteral("causal inverse / smooth step"));
  ASSERT_TRUE(std::isfinite(divergedAt)) << "the causal inverse no longer diverges: the premise of this check";
  EXPECT_TRUE(text.contains(QStringLiteral("diverged at t = %1").arg(divergedAt, 0, 'f', 1))) << divergedAt;

  // The designs page: the shifted design's 3 experiments against the per-basis 42, and the
  // relative difference of the stored operators, computed here from the K in the database.
  const auto experiments = [&](const QString& label) {
    return raw.real("SELECT experiments FROM cases WHERE run_id = ?1 AND label = ?2", id(), label + QStringLiteral(" / smooth step"));
  };
  EXPECT_EQ(experiments(QStringLiteral("shifted 5% noise")), 3.0);
  EXPECT_EQ(experiments(QStringLiteral("multisine 5% noise")), 42.0);
  EXPECT_TRUE(text.contains(QStringLiteral("The two designs compared")));
  EXPECT_TRUE(text.contains(QStringLiteral("3 against 42")));
  EXPECT_TRUE(text.contains(QStringLiteral("the shifted design needs 3 experiments instead of 42")));
  const auto storedK = [&](const QString& label) {
    return raw.float64s("SELECT K FROM cases WHERE run_id = ?1 AND label = ?2", id(), label + QStringLiteral(" / smooth step"));
  };
  const std::vector<double> shifted = storedK(QStringLiteral("shifted 5% noise")), perBasis = storedK(QStringLiteral("multisine 5% noise"));
  ASSERT_EQ(shifted.size(), 42u);
  ASSERT_EQ(perBasis.size(), 42u);
  double difference = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < shifted.size(); ++k) {
    difference += (shifted[k] - perBasis[k]) * (shifted[k] - perBasis[k]);
    norm += perBasis[k] * perBasis[k];
  }
  const double relative = std::sqrt(difference / norm);
  // Two significant digits, as the report writes numbers between 0.01 and 999 (shortNumber).
  ASSERT_GT(relative, 0.01);
  ASSERT_LT(relative, 1.0);
  EXPECT_TRUE(text.contains(QStringLiteral("The operators differ by %1 relative").arg(QString::number(relative, 'g', 2)))) << relative;

  // The tracking figure of each test reference: y_d and one series C x per case, in the study's
  // order, each the stored y_clean bit for bit (the diverged one shorter, as stored).
  const QStringList cases = caseLabels(QStringLiteral("generalization"));
  ASSERT_EQ(cases.size(), 9);
  std::set<QString> references;
  for (const QString& stem : stemsOf(folder_, QStringLiteral("reference-tracking"))) {
    SCOPED_TRACE(stem.toStdString());
    const QJsonObject json = sidecar(folder_, stem);
    const QJsonArray runs = json[QStringLiteral("runs")].toArray();
    ASSERT_EQ(runs.size(), 1);
    EXPECT_EQ(runs[0][QStringLiteral("run_id")].toInteger(), id());
    const Series series = sidecarSeries(json);
    ASSERT_EQ(series.size(), 2u + cases.size());
    const QString reference = series[0].first.chopped(QStringLiteral(": t").size());
    references.insert(reference);
    EXPECT_EQ(series[0].second, raw.series(id(), QStringLiteral("stable inverse / ") + reference, "t"));
    EXPECT_EQ(series[1].first, reference + QStringLiteral(": y_d"));
    EXPECT_EQ(series[1].second, raw.series(id(), QStringLiteral("stable inverse / ") + reference, "y_d"));
    for (qsizetype c = 0; c < cases.size(); ++c) {
      const QString entry = cases[c] + QStringLiteral(" / ") + reference;
      const auto& [name, values] = series[static_cast<std::size_t>(c) + 2];
      EXPECT_EQ(name, entry + QStringLiteral(": C x"));
      const std::vector<double> stored = raw.series(id(), entry, "y_clean");
      ASSERT_GT(stored.size(), 100u) << entry.toStdString();
      EXPECT_TRUE(values == stored) << entry.toStdString() << ": the figure does not plot the stored C x";
    }
    // A plot with a colour per case: measured 6-9% ink and thousands of colours; a blank or
    // one-colour image has neither.
    const QImage png = loadPng(QDir(folder_).filePath(stem + QStringLiteral(".png")));
    EXPECT_EQ(png.size(), QSize(1600, 1000));
    EXPECT_GT(inkFraction(png), 0.03);
    EXPECT_GT(distinctColours(png), 100u);
  }
  EXPECT_EQ(references, (std::set<QString>{QStringLiteral("smooth step"), QStringLiteral("fast step"), QStringLiteral("multisine")}));
}

TEST_F(GeneralizationReport, EachEntrysWarningsStandBesideItInReportPdf) {
  // The warnings run computed (run --json), per entry: the sine-trained case warns
  // outside-training on each of its three test references.
  std::map<QString, std::vector<std::pair<QString, QString>>> warnings;  // entry -> (code, message)
  for (const QJsonValue& c : jsonObject(study_->run.out)[QStringLiteral("runs")].toArray()[0][QStringLiteral("cases")].toArray())
    for (const QJsonValue& w : c[QStringLiteral("warnings")].toArray())
      warnings[c[QStringLiteral("label")].toString()].emplace_back(w[QStringLiteral("code")].toString(), w[QStringLiteral("message")].toString());
  for (const char* reference : {"smooth step", "fast step", "multisine"}) {
    const QString entry = QStringLiteral("sine-trained (paper) / %1").arg(QLatin1String(reference));
    ASSERT_TRUE(warnings.count(entry)) << "the premise: " << entry.toStdString() << " warns";
    EXPECT_TRUE(std::any_of(warnings[entry].begin(), warnings[entry].end(), [](const auto& w) { return w.first == QStringLiteral("outside-training"); }))
        << entry.toStdString();
  }
  const QStringList cases = caseLabels(QStringLiteral("generalization"));
  QString quiet;  // an entry without warnings
  for (const QString& c : cases)
    if (!warnings.count(c + QStringLiteral(" / smooth step"))) quiet = c + QStringLiteral(" / smooth step");
  ASSERT_FALSE(quiet.isEmpty()) << "the premise: some entry has no warning";

  // report.pdf: a warnings column in the identification and the metrics tables, and under them
  // each distinct warning once, numbered, with its code and message. Compared without white
  // space: a message wraps over lines, also at its hyphens.
  QString text = reportText(folder_);
  EXPECT_TRUE(text.contains(QStringLiteral("Warnings Each warning once"))) << text.right(1500).toStdString();
  const auto squeezed = [](QString t) { return t.remove(QRegularExpression(QStringLiteral("\\s+"))); };
  const QString flat = squeezed(text);
  std::set<std::pair<QString, QString>> distinct;
  for (const auto& [entry, list] : warnings) distinct.insert(list.begin(), list.end());
  for (const auto& [code, message] : distinct) {
    EXPECT_TRUE(flat.contains(squeezed(QStringLiteral("[%1]: %2").arg(code, message)))) << code.toStdString() << ": " << message.toStdString();
  }
  // The metrics table's row of a warned entry names a marker W<k>; an entry without warnings
  // shows none. A row runs from its label to the next row's "<run id> generalization / ".
  const auto row = [&](const QString& entry) {
    const QString start = QStringLiteral("%1 generalization / %2").arg(id()).arg(entry);
    const qsizetype at = text.lastIndexOf(start);  // the metrics table comes after the methods table
    if (at < 0) return QString();
    const qsizetype next = text.indexOf(QStringLiteral("%1 generalization / ").arg(id()), at + start.size());
    return text.mid(at + start.size(), next < 0 ? 300 : next - at - start.size());
  };
  const QRegularExpression marker(QStringLiteral("\\bW\\d+\\b"));
  const QString warned = row(QStringLiteral("sine-trained (paper) / smooth step"));
  ASSERT_FALSE(warned.isEmpty()) << "no metrics row of the sine-trained entry";
  EXPECT_TRUE(warned.contains(marker)) << warned.toStdString();
  const QString plain = row(quiet);
  ASSERT_FALSE(plain.isEmpty()) << "no metrics row of " << quiet.toStdString();
  EXPECT_FALSE(plain.contains(marker)) << quiet.toStdString() << ": " << plain.toStdString();
  EXPECT_FALSE(plain.contains(QStringLiteral("not computed"))) << plain.toStdString();
}

TEST_F(GeneralizationReport, RegularisationFigureHoldsTheStoredRidgePathAndChosenLambda) {
  RawFile raw(study_->db);
  const QStringList stems = stemsOf(folder_, QStringLiteral("regularisation"));
  ASSERT_EQ(stems.size(), 2);
  std::set<QString> drawn;
  for (const QString& stem : stems) {
    SCOPED_TRACE(stem.toStdString());
    const Series series = sidecarSeries(sidecar(folder_, stem));
    ASSERT_EQ(series.size(), 5u);
    const QString label = series[0].first.chopped(QStringLiteral(": lambda").size());
    drawn.insert(label);
    // The path is stored with every entry of the case; the figure draws it as stored.
    const QString entry = label + QStringLiteral(" / smooth step");
    const std::vector<double> lambda = raw.series(id(), entry, "ridge.lambda"), criterion = raw.series(id(), entry, "ridge.criterion");
    ASSERT_GT(lambda.size(), 10u);
    ASSERT_EQ(criterion.size(), lambda.size());
    EXPECT_EQ(series[0].second, lambda);
    EXPECT_EQ(series[1].first, label + QStringLiteral(": criterion"));
    EXPECT_EQ(series[1].second, criterion);
    EXPECT_EQ(series[2].second, raw.series(id(), entry, "ridge.residual"));
    EXPECT_EQ(series[3].second, raw.series(id(), entry, "ridge.norm"));
    // The chosen lambda is cases.lambda, bit for bit, and lies between the grid neighbours of
    // the stored criterion's first minimum (core/regularisation.cpp refines it there).
    const std::vector<double>& chosen = series[4].second;
    ASSERT_EQ(chosen.size(), 3u);
    EXPECT_EQ(chosen[0], raw.real("SELECT lambda FROM cases WHERE run_id = ?1 AND label = ?2", id(), entry));
    const std::size_t best = static_cast<std::size_t>(std::min_element(criterion.begin(), criterion.end()) - criterion.begin());
    EXPECT_GE(chosen[0], lambda[best > 0 ? best - 1 : 0]);
    EXPECT_LE(chosen[0], lambda[std::min(best + 1, lambda.size() - 1)]);
    const QImage png = loadPng(QDir(folder_).filePath(stem + QStringLiteral(".png")));
    EXPECT_EQ(png.size(), QSize(1600, 1000));
    EXPECT_GT(inkFraction(png), 0.03);
  }
  EXPECT_EQ(drawn, (std::set<QString>{QStringLiteral("ridge gcv 5% noise"), QStringLiteral("ridge holdout 5% noise")}));
}

// =============================================================================================
// A report draws what is stored: a metric changed with SQLite reaches the methods table.

TEST(StoredReport, MethodsTableFollowsAMetricChangedBehindKoopinvsBack) {
  const StoredStudy study(QStringLiteral("generalization"));
  ASSERT_EQ(study.run.exitCode, 0) << study.run.err.toStdString();
  ASSERT_EQ(study.ids.size(), 1u);
  const std::int64_t id = study.ids.front();
  const QString entry = QStringLiteral("multisine per-basis / smooth step");
  const QString before = reportText(study.report(QStringLiteral("before"), QStringLiteral("generalization")));
  double stored = 0.0;
  {
    RawFile raw(study.db);
    stored = storedMetric(raw, id, entry, QStringLiteral("clean_max_abs_error"));
    // 7.5e-3: far from every error of the run, and written "7.5e-3" by the report.
    EXPECT_EQ(raw.real("UPDATE metrics SET value = 0.0075 WHERE name = 'clean_max_abs_error' AND case_id = "
                       "(SELECT id FROM cases WHERE run_id = ?1 AND label = ?2) RETURNING value",
                       id, entry),
              0.0075);
  }
  ASSERT_GT(stored, 1e-4) << "the premise: the per-basis error on the smooth step is 1.3e-4";
  ASSERT_LT(stored, 2e-4);
  const QString after = reportText(study.report(QStringLiteral("after"), QStringLiteral("generalization")));
  // Before: per-basis and shifted both read 1.3e-4 on the smooth step. After: the per-basis cell
  // reads the stored 7.5e-3, and the designs page's ratio shifted / per-basis follows it.
  EXPECT_EQ(before.count(QStringLiteral("1.3e-4 (floor 1.6e-6)")), 2) << before.toStdString();
  EXPECT_EQ(after.count(QStringLiteral("1.3e-4 (floor 1.6e-6)")), 1);
  EXPECT_FALSE(before.contains(QStringLiteral("7.5e-3 (floor 1.6e-6)")));
  EXPECT_TRUE(after.contains(QStringLiteral("7.5e-3 (floor 1.6e-6)"))) << after.toStdString();
  EXPECT_TRUE(before.contains(QStringLiteral("1.00 (1.3e-4 / 1.3e-4)")));
  EXPECT_TRUE(after.contains(QStringLiteral("0.02 (1.3e-4 / 7.5e-3)")));
}

// =============================================================================================
// Theorem 2 over noise levels, on a reduced copy of the noise-sweep study.

TEST(NoiseSweepReport, FigureAndTheorem2TableShowTheMediansOfTheStoredMetrics) {
  // Two levels, five seeds, M = 1, 4, 16: 30 entries, about 4 s of compute.
  QTemporaryDir dir;
  const std::optional<QByteArray> original = fileBytes(QStringLiteral(KOOPINV_SOURCE_DIR "/assets/studies/noise-sweep.json"));
  ASSERT_TRUE(original.has_value());
  QJsonObject study = jsonObject(*original);
  study[QStringLiteral("name")] = QStringLiteral("noise-sweep-short");
  QJsonArray levels;
  for (const QJsonValue& c : study[QStringLiteral("cases")].toArray())
    if (c[QStringLiteral("label")] == QStringLiteral("5%") || c[QStringLiteral("label")] == QStringLiteral("40%")) levels.append(c);
  ASSERT_EQ(levels.size(), 2);
  study[QStringLiteral("cases")] = levels;
  study[QStringLiteral("seeds")] = QJsonArray{1, 2, 3, 4, 5};
  study[QStringLiteral("sweep")] = QJsonObject{{QStringLiteral("identification.repetitions"), QJsonArray{1, 4, 16}}};
  koopinv::testing::writeFile(dir.filePath(QStringLiteral("short.json")), QJsonDocument(study).toJson());
  const QString db = dir.filePath(QStringLiteral("F.sqlite"));
  const Outcome run = koopinvIn(dir.path(), {QStringLiteral("run"), QStringLiteral("short.json"), QStringLiteral("--db"), db,
                                             QStringLiteral("--out"), QStringLiteral("D"), QStringLiteral("--json")});
  ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
  const std::vector<std::int64_t> ids = runIds(jsonObject(run.out));
  ASSERT_EQ(ids.size(), 5u);
  const QString folder = dir.filePath(QStringLiteral("D/noise-sweep-short-%1").arg(ids.front()));

  // The medians over the seeds per level and M, from the stored metrics.
  const std::vector<int> M{1, 4, 16};
  std::map<QString, std::vector<double>> medians;
  {
    RawFile raw(db);
    for (const QString& level : {QStringLiteral("5%"), QStringLiteral("40%")})
      for (const int m : M) {
        std::vector<double> values;
        for (const std::int64_t id : ids)
          values.push_back(storedMetric(raw, id, QStringLiteral("%1 repetitions=%2").arg(level).arg(m), QStringLiteral("clean_rms_error")));
        ASSERT_TRUE(std::all_of(values.begin(), values.end(), [](double v) { return v > 0.0; })) << level.toStdString() << " M=" << m;
        medians[level].push_back(median(values));
      }
  }

  // The noise-sweep figure: its sidecar names every run, and its medians are those, bit for bit
  // (the median of five values is one of them).
  const QStringList stems = stemsOf(folder, QStringLiteral("noise-sweep"));
  ASSERT_EQ(stems.size(), 1);
  const QJsonObject json = sidecar(folder, stems.front());
  std::vector<std::int64_t> listed;
  std::set<std::int64_t> seeds;
  for (const QJsonValue& r : json[QStringLiteral("runs")].toArray()) {
    listed.push_back(r[QStringLiteral("run_id")].toInteger(-1));
    seeds.insert(r[QStringLiteral("seed")].toInteger(-1));
  }
  EXPECT_EQ(listed, ids);
  EXPECT_EQ(seeds, (std::set<std::int64_t>{1, 2, 3, 4, 5}));
  std::map<QString, std::vector<double>> plotted;
  for (const auto& [name, values] : sidecarSeries(json)) plotted[name] = values;
  for (const auto& [level, values] : medians) {
    EXPECT_EQ(plotted[level + QStringLiteral(": M")], (std::vector<double>{1, 4, 16})) << level.toStdString();
    EXPECT_EQ(plotted[level + QStringLiteral(": median clean_rms_error")], values) << level.toStdString();
    EXPECT_EQ(plotted[level + QStringLiteral(": every run")].size(), ids.size() * M.size()) << level.toStdString();
  }
  const QImage png = loadPng(QDir(folder).filePath(stems.front() + QStringLiteral(".png")));
  EXPECT_EQ(png.size(), QSize(1600, 1000));
  EXPECT_GT(inkFraction(png), 0.03);

  // The Theorem 2 table: per level a row such as "5%  6.7e-4  2.6e-4  2.62  -0.35  0": the
  // median at the smallest and the largest M, their ratio, the fitted slope, the diverged entries.
  const QStringList page = pageTexts(QDir(folder).filePath(QStringLiteral("report.pdf")));
  const QString text = page.join(QLatin1Char('\n'));
  for (const auto& [level, values] : medians) {
    SCOPED_TRACE(level.toStdString());
    const QRegularExpression row(QStringLiteral("^\\s*%1\\s+(\\S+)\\s+(\\S+)\\s+(\\S+)\\s+(\\S+)\\s+(\\d+)\\s*$").arg(QRegularExpression::escape(level)),
                                 QRegularExpression::MultilineOption);
    const QRegularExpressionMatch match = row.match(text);
    ASSERT_TRUE(match.hasMatch()) << text.toStdString();
    // The least-squares slope of log median against log M, from the stored metrics.
    double mx = 0.0, my = 0.0, sxy = 0.0, sxx = 0.0;
    for (std::size_t j = 0; j < M.size(); ++j) mx += std::log(M[j]) / 3.0, my += std::log(values[j]) / 3.0;
    for (std::size_t j = 0; j < M.size(); ++j)
      sxy += (std::log(M[j]) - mx) * (std::log(values[j]) - my), sxx += (std::log(M[j]) - mx) * (std::log(M[j]) - mx);
    const double slope = sxy / sxx;
    EXPECT_EQ(match.captured(4), QString::number(slope, 'g', 2)) << "the table's slope is not that of the stored medians";
    EXPECT_EQ(match.captured(3), QString::number(values.front() / values.back(), 'g', 3));
    EXPECT_EQ(match.captured(5), QStringLiteral("0"));
    // Theorem 2: averaging O over M repetitions scales the error like 1/sqrt(M), a slope of
    // -0.5. A single seed's error scatters by a factor of about 2 (sd of log error 0.4 to 0.7,
    // measured over 20 seeds at these settings), so the slope of the median of 5 seeds scatters
    // with sd 0.14 between sets of seeds; 0.3 is two of them. It still fails for an error that
    // does not fall with M (slope 0) or falls like 1/M (slope -1).
    EXPECT_NEAR(match.captured(4).toDouble(), -0.5, 0.3);
  }
  // Over several seeds the entries are summarised per noise level (a table of medians per M),
  // not listed one by one.
  const QString reading = reportText(folder);
  EXPECT_TRUE(reading.contains(QStringLiteral("the 30 entries of its 5 runs (seeds) are summarised per noise level below"))) << reading.toStdString();
  EXPECT_TRUE(reading.contains(QStringLiteral("noise level 5%")));
  EXPECT_TRUE(reading.contains(QStringLiteral("noise level 40%")));
  EXPECT_FALSE(reading.contains(QStringLiteral("Tracking metrics")));
}

// =============================================================================================
// A run identified from measured files: K and its diagnostics, nothing tracked.

TEST(MeasuredReport, SaysIdentifiedFromMeasuredFilesAndDrawsNoTracking) {
  QTemporaryDir dir;
  const QString db = dir.filePath(QStringLiteral("m.sqlite"));
  for (const QStringList& command : {QStringList{QStringLiteral("design"), QStringLiteral("paper-nominal"), QStringLiteral("--out"), QStringLiteral("plan")},
                                     QStringList{QStringLiteral("simulate-rig"), QStringLiteral("paper-nominal"), QStringLiteral("plan"),
                                                 QStringLiteral("--out"), QStringLiteral("measured")},
                                     QStringList{QStringLiteral("identify"), QStringLiteral("plan"), QStringLiteral("--measured"),
                                                 QStringLiteral("measured"), QStringLiteral("--db"), db},
                                     QStringList{QStringLiteral("report"), QStringLiteral("1"), QStringLiteral("--db"), db, QStringLiteral("--out"),
                                                 QStringLiteral("rep")}}) {
    const Outcome step = koopinvIn(dir.path(), command);
    ASSERT_EQ(step.exitCode, 0) << command.join(QLatin1Char(' ')).toStdString() << ": " << step.err.toStdString();
  }
  const QStringList measured = QDir(dir.filePath(QStringLiteral("measured"))).entryList({QStringLiteral("*.rep-*.csv")}, QDir::Files);
  ASSERT_EQ(measured.size(), 42) << "paper-nominal: 42 experiments, 1 repetition";
  const QString folder = dir.filePath(QStringLiteral("rep/paper-nominal-1"));

  // The identification figure only, K as stored; no tracking or error figure.
  QStringList stems;
  for (const auto& f : figureStems(filesIn(folder), QStringLiteral(".png"))) stems << f.stem;
  EXPECT_EQ(stems, QStringList{QStringLiteral("fig1-identification")});
  RawFile raw(db);
  const Series series = sidecarSeries(sidecar(folder, QStringLiteral("fig1-identification")));
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[1].first, QStringLiteral("default: K"));
  EXPECT_EQ(series[1].second, raw.float64s("SELECT K FROM cases WHERE run_id = ?1", 1));
  const QImage png = loadPng(QDir(folder).filePath(QStringLiteral("fig1-identification.png")));
  EXPECT_GT(inkFraction(png), 0.03);

  // The title page says where K came from; the metrics table that nothing was tracked (no
  // paper-claim verdict, no divergence); the replay is the identify command on the same files.
  const QString text = reportText(folder);
  EXPECT_TRUE(text.contains(QStringLiteral("Run 1 was identified from 42 measured files"))) << text.left(1500).toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("identified from measurements; nothing tracked")));
  EXPECT_FALSE(text.contains(QStringLiteral("diverged"))) << text.toStdString();
  EXPECT_FALSE(text.contains(QStringLiteral("max error at most 1e-8"))) << "a paper claim for a run that tracked nothing";
  QString compact = text;
  compact.remove(QRegularExpression(QStringLiteral("\\s")));
  const QString replay = QStringLiteral("koopinv identify %1 --measured %2")
                             .arg(QFileInfo(dir.filePath(QStringLiteral("plan"))).absoluteFilePath(),
                                  QFileInfo(dir.filePath(QStringLiteral("measured"))).absoluteFilePath());
  EXPECT_TRUE(compact.contains(QString(replay).remove(QLatin1Char(' ')))) << replay.toStdString();
  EXPECT_FALSE(text.contains(QStringLiteral("koopinv run paper-nominal"))) << "a simulated replay for a measured run";
}

}  // namespace
