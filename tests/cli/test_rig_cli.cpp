// SPDX-License-Identifier: GPL-3.0-or-later
// The real-plant commands end to end through the binary: design -> simulate-rig -> identify ->
// feedforward -> simulate-rig --apply reproduces `koopinv run` (the same K, the same input, the
// same tracking), with and without noise, for both designs; and every bad measurement of the
// table in docs/real-plant.md gets its message, exit code 2 and nothing
// stored.

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <gtest/gtest.h>

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>

#include "tests/support/files.h"
#include "tests/support/koopinv_process.h"

namespace {

using koopinv::testing::fileBytes;
using koopinv::testing::jsonObject;
using koopinv::testing::koopinvIn;
using koopinv::testing::Outcome;

/// A small study on the paper's plant, quick to design, measure and identify: N = 3, 40 samples
/// over [10, 19.75], M = 3 repetitions under 5% noise, tracking a sine over [0, 30].
QJsonObject smallStudy() {
  return QJsonDocument::fromJson(R"({
    "name": "small",
    "seed": 5,
    "plant": {"numerator": [1, 1, -2], "denominator": [1, 3.5, 5.5, 4, 1], "G": "input"},
    "relative_degree": 2,
    "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.3, "phase": 0},
    "operator": {"N": 3, "dt": 0.5},
    "identification": {"samples": {"first": 10, "step": 0.25, "count": 40}, "repetitions": 3,
                       "disturbance": {"w": 0.05, "h": 0.05, "hold": 0.01}},
    "tracking": {"horizon": 30, "window": [10, 30], "disturbance": {"w": 0.02, "h": 0.02, "hold": 0.01}},
    "store_series": "all"
  })").object();
}

class Rig : public ::testing::Test {
 public:
  QTemporaryDir dir;
  QString path(const QString& name) const { return dir.filePath(name); }
  Outcome koopinv(const QStringList& arguments) const { return koopinvIn(dir.path(), arguments); }
  Outcome ok(const QStringList& arguments) const {
    const Outcome outcome = koopinv(arguments);
    EXPECT_EQ(outcome.exitCode, 0) << arguments.join(' ').toStdString() << "\n" << outcome.err.toStdString();
    return outcome;
  }
  QString write(const QString& name, const QByteArray& bytes) const {
    koopinv::testing::writeFile(path(name), bytes);
    return path(name);
  }
  QString writeStudy(const QString& name, const QJsonObject& study) const { return write(name, QJsonDocument(study).toJson()); }
};

/// The first entry of a `--json` run.
QJsonObject firstEntry(const Outcome& run) {
  return jsonObject(run.out)[QStringLiteral("runs")].toArray().at(0)[QStringLiteral("cases")].toArray().at(0).toObject();
}

double relativeDifference(const QJsonArray& a, const QJsonArray& b) {
  EXPECT_EQ(a.size(), b.size());
  double diff = 0.0, norm = 0.0;
  for (qsizetype i = 0; i < a.size(); ++i) {
    diff += std::pow(a[i].toDouble() - b[i].toDouble(), 2);
    norm += std::pow(b[i].toDouble(), 2);
  }
  return std::sqrt(diff / norm);
}

/// A CSV as rows of numbers, header dropped.
std::vector<std::vector<double>> rows(const QByteArray& text) {
  std::vector<std::vector<double>> result;
  const QList<QByteArray> lines = text.trimmed().split('\n');
  for (qsizetype i = 1; i < lines.size(); ++i) {
    std::vector<double> row;
    for (const QByteArray& cell : lines[i].split(',')) row.push_back(cell.toDouble());
    result.push_back(row);
  }
  return result;
}

/// design -> simulate-rig -> identify for `study`; returns identify's JSON entry.
QJsonObject identifiedOnTheRig(const Rig& rig, const QString& study, const QStringList& designOptions = {}) {
  rig.ok(QStringList{QStringLiteral("design"), study, QStringLiteral("--out"), rig.path(QStringLiteral("plan"))} + designOptions);
  rig.ok(QStringList{QStringLiteral("simulate-rig"), study, rig.path(QStringLiteral("plan")), QStringLiteral("--out"),
                     rig.path(QStringLiteral("measured"))} + designOptions);
  const Outcome identified = rig.ok({QStringLiteral("identify"), rig.path(QStringLiteral("plan")), QStringLiteral("--measured"),
                                     rig.path(QStringLiteral("measured")), QStringLiteral("--json")});
  return jsonObject(identified.out);
}

TEST_F(Rig, TheLoopReproducesTheInProcessRunWithNoiseAndRepetitions) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  const QJsonObject measured = identifiedOnTheRig(*this, study);
  EXPECT_EQ(measured[QStringLiteral("status")].toString(), QStringLiteral("identified"));
  EXPECT_EQ(measured[QStringLiteral("experiments")].toInt(), 3 * 8);  // M (2N + r)
  EXPECT_TRUE(measured[QStringLiteral("metrics")].isNull());
  const Outcome run = ok({QStringLiteral("run"), study, QStringLiteral("--json"), QStringLiteral("--no-report")});
  const QJsonObject inProcess = firstEntry(run);
  // The same streams, the same readings (17 significant digits read back exactly), the same
  // assembly and average: the same K. The acceptance bound is 1e-9 relative; measured 0.
  EXPECT_LE(relativeDifference(measured[QStringLiteral("K")].toArray(), inProcess[QStringLiteral("K")].toArray()), 1e-9);
  EXPECT_EQ(measured[QStringLiteral("K")], inProcess[QStringLiteral("K")]);

  // The feedforward input of the measured K for the study's reference, applied by the rig from
  // t = 0 with the tracking disturbance of the same seed, is the in-process tracking run.
  write(QStringLiteral("sine.json"), R"({"kind": "sine", "amplitude": 1, "frequency": 0.3})");
  const QString id = QString::number(measured[QStringLiteral("run_id")].toInteger());
  const Outcome fed = ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("sine.json")),
                          QStringLiteral("-o"), path(QStringLiteral("u.csv"))});
  EXPECT_TRUE(fed.out.contains("starts (N - 1) dt = 1 s before")) << fed.out.toStdString();
  const std::vector<std::vector<double>> u = rows(fileBytes(path(QStringLiteral("u.csv"))).value());
  ASSERT_EQ(u.size(), 3101u);  // t = -1 .. 30
  EXPECT_EQ(u.front()[0], -1.0);
  QByteArray fromZero = "t,u\n";
  for (const std::vector<double>& row : u)
    if (row[0] >= -1e-12) fromZero += QByteArray::number(row[0], 'g', 17) + ',' + QByteArray::number(row[1], 'g', 17) + '\n';
  write(QStringLiteral("u0.csv"), fromZero);
  ok({QStringLiteral("simulate-rig"), study, QStringLiteral("--apply"), path(QStringLiteral("u0.csv")), QStringLiteral("-o"),
      path(QStringLiteral("y.csv"))});
  const std::vector<std::vector<double>> y = rows(fileBytes(path(QStringLiteral("y.csv"))).value());

  const QString runId = QString::number(jsonObject(run.out)[QStringLiteral("runs")].toArray().at(0)[QStringLiteral("run_id")].toInteger());
  ok({QStringLiteral("runs"), QStringLiteral("export"), runId, QStringLiteral("--case"), QStringLiteral("default"), QStringLiteral("-o"),
      path(QStringLiteral("inprocess.csv"))});
  const std::vector<std::vector<double>> series = rows(fileBytes(path(QStringLiteral("inprocess.csv"))).value());  // t,y_d,u,y,y_clean
  ASSERT_EQ(series.size(), y.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    EXPECT_EQ(series[k][2], u[k + 100][1]) << "u at t = " << series[k][0];  // the same input, bit for bit
    EXPECT_EQ(series[k][3], y[k][1]) << "y at t = " << series[k][0];       // the same noisy output
    if (series[k][0] >= 10.0) worst = std::max(worst, std::abs(y[k][1] - series[k][1]));
  }
  EXPECT_EQ(worst, inProcess[QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble());
}

TEST_F(Rig, ThePapersDisturbedStudyLoopsToTheSameOperatorAndTrackingError) {
  // Section V.B through the rig: 42 experiments with 5% disturbances, seed 1.
  const QJsonObject measured = identifiedOnTheRig(*this, QStringLiteral("paper-disturbed"));
  const Outcome run = ok({QStringLiteral("run"), QStringLiteral("paper-disturbed"), QStringLiteral("--json"), QStringLiteral("--no-report")});
  const QJsonObject inProcess = firstEntry(run);
  EXPECT_EQ(measured[QStringLiteral("K")], inProcess[QStringLiteral("K")]);  // bit for bit (acceptance: 1e-9 relative)
  write(QStringLiteral("sine.json"), R"({"kind": "sine", "amplitude": 1, "frequency": 0.1})");
  ok({QStringLiteral("feedforward"), QString::number(measured[QStringLiteral("run_id")].toInteger()), QStringLiteral("--reference"),
      path(QStringLiteral("sine.json")), QStringLiteral("-o"), path(QStringLiteral("u.csv"))});
  // Applied from t = 0, as koopinv run applies it, with the tracking disturbance of seed 1.
  QByteArray fromZero = "t,u\n";
  for (const std::vector<double>& row : rows(fileBytes(path(QStringLiteral("u.csv"))).value()))
    if (row[0] >= -1e-12) fromZero += QByteArray::number(row[0], 'g', 17) + ',' + QByteArray::number(row[1], 'g', 17) + '\n';
  write(QStringLiteral("u0.csv"), fromZero);
  ok({QStringLiteral("simulate-rig"), QStringLiteral("paper-disturbed"), QStringLiteral("--apply"), path(QStringLiteral("u0.csv")),
      QStringLiteral("-o"), path(QStringLiteral("y.csv"))});
  double worst = 0.0;
  for (const std::vector<double>& row : rows(fileBytes(path(QStringLiteral("y.csv"))).value()))
    if (row[0] >= 50.5 - 1e-9) worst = std::max(worst, std::abs(row[1] - std::sin(0.1 * row[0])));
  // The same max |y - y_d| over the window [50.5, 100] as koopinv run's (measured: equal to the
  // last digit; y_d here is sin computed in the test, so 1e-15 leaves room for its rounding).
  EXPECT_NEAR(worst, inProcess[QStringLiteral("metrics")][QStringLiteral("max_abs_error")].toDouble(), 1e-15);
}

TEST_F(Rig, TheShiftedDesignLoopsToo) {
  QJsonObject study = smallStudy();
  QJsonObject identification = study[QStringLiteral("identification")].toObject();
  identification[QStringLiteral("design")] = QStringLiteral("shifted");
  identification[QStringLiteral("settle")] = 8;
  identification.remove(QStringLiteral("disturbance"));
  study[QStringLiteral("identification")] = identification;
  const QString file = writeStudy(QStringLiteral("shifted.json"), study);
  const QJsonObject measured = identifiedOnTheRig(*this, file);
  EXPECT_EQ(measured[QStringLiteral("experiments")].toInt(), 3 * 3);  // M (1 + r)
  EXPECT_EQ(QDir(path(QStringLiteral("plan"))).entryList({QStringLiteral("experiment-*.csv")}).size(), 3);
  const QJsonObject inProcess = firstEntry(ok({QStringLiteral("run"), file, QStringLiteral("--json"), QStringLiteral("--no-store")}));
  // Noise-free: the rig's three repetitions are one experiment averaged, (a + a + a) / 3, which
  // may differ from a in the last bit; 1e-9 relative is the acceptance bound.
  EXPECT_LE(relativeDifference(measured[QStringLiteral("K")].toArray(), inProcess[QStringLiteral("K")].toArray()), 1e-9);
  const QJsonObject manifest = jsonObject(fileBytes(path(QStringLiteral("plan/manifest.json"))).value());
  EXPECT_EQ(manifest[QStringLiteral("design")].toString(), QStringLiteral("shifted"));
  EXPECT_EQ(manifest[QStringLiteral("duration")].toDouble(), 19.75 + 2 * 0.5);  // t_J + (N - 1) dt
  EXPECT_TRUE(fileBytes(path(QStringLiteral("plan/PLAN.txt")))->contains("settled from its start by t = 8 s"));
}

TEST_F(Rig, APlanNamesItsFilesWithTheirHashesAndSaysWhatToDo) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  ok({QStringLiteral("design"), study, QStringLiteral("--out"), path(QStringLiteral("plan"))});
  const QJsonObject manifest = jsonObject(fileBytes(path(QStringLiteral("plan/manifest.json"))).value());
  EXPECT_EQ(manifest[QStringLiteral("N")].toInt(), 3);
  EXPECT_EQ(manifest[QStringLiteral("dt")].toDouble(), 0.5);
  EXPECT_EQ(manifest[QStringLiteral("r")].toInt(), 2);
  EXPECT_EQ(manifest[QStringLiteral("repetitions")].toInt(), 3);
  EXPECT_EQ(manifest[QStringLiteral("sample_times")].toArray().size(), 40);
  EXPECT_TRUE(manifest[QStringLiteral("koopinv")].toString().startsWith(QStringLiteral("koopinv ")));
  const QJsonArray experiments = manifest[QStringLiteral("experiments")].toArray();
  ASSERT_EQ(experiments.size(), 8);
  const QByteArray first = fileBytes(path(QStringLiteral("plan/experiment-01.csv"))).value();
  EXPECT_TRUE(first.startsWith("t,u\n0,"));
  EXPECT_EQ(experiments[0][QStringLiteral("sha256")].toString(),
            QString::fromLatin1(QCryptographicHash::hash(first, QCryptographicHash::Sha256).toHex()));
  EXPECT_EQ(experiments[0][QStringLiteral("input")].toString(), QStringLiteral("u = phi_1(t) = y_d(t + 2 dt)"));
  const QByteArray plan = fileBytes(path(QStringLiteral("plan/PLAN.txt"))).value();
  EXPECT_TRUE(plan.contains("Repeat every experiment M = 3 time(s)"));
  EXPECT_TRUE(plan.contains("experiment-NN.rep-m.csv"));
  // A second design into the same folder overwrites nothing.
  const Outcome again = koopinv({QStringLiteral("design"), study, QStringLiteral("--out"), path(QStringLiteral("plan"))});
  EXPECT_EQ(again.exitCode, 2);
  EXPECT_TRUE(again.err.contains("--out: expected a new or empty folder")) << again.err.toStdString();
}

TEST_F(Rig, FeedforwardFromACsvHoldsItsEndsAndEstimatesMissingDerivatives) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  const QString id = QString::number(identifiedOnTheRig(*this, study)[QStringLiteral("run_id")].toInteger());
  // A smooth step 0 -> 1 over [5, 10] sampled every 0.01 s on [0, 20], with and without its
  // exact derivatives (q = 3: s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7).
  QByteArray exact = "t,y_d,y_d1,y_d2\n", plain = "t,y_d\n";
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k, tau = std::clamp((t - 5.0) / 5.0, 0.0, 1.0);
    const double s = ((((-20 * tau + 70) * tau - 84) * tau + 35) * tau) * tau * tau * tau;
    const double ds = (((-140 * tau + 420) * tau - 420) * tau + 140) * tau * tau * tau / 5.0;
    const double dds = (((-840 * tau + 2100) * tau - 1680) * tau + 420) * tau * tau / 25.0;
    exact += QByteArray::number(t, 'g', 17) + ',' + QByteArray::number(s, 'g', 17) + ',' + QByteArray::number(ds, 'g', 17) + ',' +
             QByteArray::number(dds, 'g', 17) + '\n';
    plain += QByteArray::number(t, 'g', 17) + ',' + QByteArray::number(s, 'g', 17) + '\n';
  }
  write(QStringLiteral("exact.csv"), exact);
  write(QStringLiteral("plain.csv"), plain);
  const Outcome a = ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("exact.csv")),
                        QStringLiteral("-o"), path(QStringLiteral("ua.csv"))});
  EXPECT_TRUE(a.err.contains("y_d is held at its first value 0 before t = 0 and at its last value 1 after t = 20")) << a.err.toStdString();
  EXPECT_FALSE(a.err.contains("Savitzky-Golay"));
  const Outcome b = ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("plain.csv")),
                        QStringLiteral("-o"), path(QStringLiteral("ub.csv"))});
  EXPECT_TRUE(b.err.contains("warning: ")) << b.err.toStdString();
  EXPECT_TRUE(b.err.contains("Savitzky-Golay differentiator")) << b.err.toStdString();
  const std::vector<std::vector<double>> ua = rows(fileBytes(path(QStringLiteral("ua.csv"))).value());
  const std::vector<std::vector<double>> ub = rows(fileBytes(path(QStringLiteral("ub.csv"))).value());
  ASSERT_EQ(ua.size(), ub.size());
  EXPECT_EQ(ua.front()[0], 0.0);  // y_d moves at 5, 4 s after the CSV starts: no extension needed
  double worst = 0.0, size = 0.0;
  for (std::size_t k = 0; k < ua.size(); ++k) {
    worst = std::max(worst, std::abs(ua[k][1] - ub[k][1]));
    size = std::max(size, std::abs(ua[k][1]));
  }
  // The filter (degree 4 over 13 samples) is exact for quartics; the step's degree-7 polynomial
  // errs by ~1e-6 of its second derivative's scale: 1e-3 of max |u| bounds it with margin.
  EXPECT_LT(worst, 1e-3 * size);
  EXPECT_GT(worst, 0.0);  // estimated, not copied
}

// ---- Bad measurements: one test per row of the table in docs/real-plant.md

struct BadMeasurement {
  const char* name;
  std::function<void(const Rig&)> spoil;  ///< changes plan/ or measured/
  QStringList extra;                      ///< more identify options
  const char* message;                    ///< with {dir} for the temporary folder
};

void replaceLine(const QString& file, int line, const QByteArray& text) {
  QList<QByteArray> lines = fileBytes(file).value().split('\n');
  lines[line - 1] = text;
  koopinv::testing::writeFile(file, lines.join('\n'));
}

QString measuredFile(const Rig& rig) { return rig.path(QStringLiteral("measured/experiment-03.rep-2.csv")); }

const BadMeasurement kBadMeasurements[] = {
    {"missing_column", [](const Rig& r) {
       QByteArray text = "t\n";
       for (const std::vector<double>& row : rows(fileBytes(measuredFile(r)).value())) text += QByteArray::number(row[0], 'g', 17) + '\n';
       koopinv::testing::writeFile(measuredFile(r), text); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:1: expected the header t,y, got \"t\" (column y is missing)"},
    {"extra_column", [](const Rig& r) { replaceLine(measuredFile(r), 1, "t,y,temperature"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:1: expected the header t,y, got \"t,y,temperature\" (column temperature is not expected)"},
    {"other_order", [](const Rig& r) { replaceLine(measuredFile(r), 1, "y,t"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:1: expected the header t,y, got \"y,t\" (the columns are in another order)"},
    {"semicolons", [](const Rig& r) { replaceLine(measuredFile(r), 1, "t;y"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:1: expected the header t,y, got \"t;y\" (cells are separated by ',', not ';')"},
    {"decimal_comma", [](const Rig& r) { replaceLine(measuredFile(r), 5, "0,03,0,25"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:5: expected 2 cells (t,y), got 4: a decimal comma? Numbers are read with '.', e.g. 0.5 and not 0,5"},
    {"nan_cell", [](const Rig& r) { replaceLine(measuredFile(r), 7, "0.05,NaN"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:7: column y: expected a finite number, got \"NaN\""},
    {"empty_cell", [](const Rig& r) { replaceLine(measuredFile(r), 8, "0.06,"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv:8: column y: expected a finite number, got an empty cell"},
    {"grid_too_short", [](const Rig& r) {
       const QList<QByteArray> lines = fileBytes(measuredFile(r)).value().split('\n');
       koopinv::testing::writeFile(measuredFile(r), lines.mid(0, 1501).join('\n') + '\n'); }, {},
     "{dir}/measured/experiment-03.rep-2.csv: no sample at t = 15, which the identification reads (the file covers [0, 14.99]; the plan reads from 10 to 19.75)"},
    {"off_the_grid", [](const Rig& r) { replaceLine(measuredFile(r), 1002, "10.004,0.1"); }, {},
     "{dir}/measured/experiment-03.rep-2.csv: no sample at t = 10, which the identification reads (the nearest are t = 9.99 and 10.004); record on the plan's grid, or pass --interpolate to interpolate linearly"},
    {"missing_experiment", [](const Rig& r) { QFile::remove(r.path(QStringLiteral("measured/experiment-05.rep-1.csv"))); }, {},
     "{dir}/measured/experiment-05.rep-1.csv: missing: expected the measured output of experiment 5 (experiment-05.csv), repetition 1 of 3"},
    {"missing_repetition", [](const Rig& r) { QFile::remove(r.path(QStringLiteral("measured/experiment-08.rep-3.csv"))); }, {},
     "{dir}/measured/experiment-08.rep-3.csv: missing: expected the measured output of experiment 8 (experiment-08.csv), repetition 3 of 3"},
    {"changed_experiment", [](const Rig& r) { replaceLine(r.path(QStringLiteral("plan/experiment-02.csv")), 3, "0.01,0.5"); }, {},
     "{dir}/plan/experiment-02.csv: its SHA-256 is "},
    {"extra_measurement", [](const Rig& r) {
       QFile::copy(r.path(QStringLiteral("measured/experiment-01.rep-1.csv")), r.path(QStringLiteral("measured/experiment-09.rep-1.csv"))); }, {},
     "{dir}/measured/experiment-09.rep-1.csv: not in the plan (8 experiment(s) x 3 repetition(s)): koopinv would ignore it; remove it, or design the plan with the repetitions you recorded"},
    {"no_manifest", [](const Rig& r) { QFile::remove(r.path(QStringLiteral("plan/manifest.json"))); }, {},
     "{dir}/plan/manifest.json: no experiment plan here: expected the manifest.json that koopinv design writes"},
};

class BadMeasurementTest : public Rig, public ::testing::WithParamInterface<BadMeasurement> {};

TEST_P(BadMeasurementTest, GetsItsMessageAndExitCode2AndNothingIsStored) {
  const BadMeasurement& row = GetParam();
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  ok({QStringLiteral("design"), study, QStringLiteral("--out"), path(QStringLiteral("plan"))});
  ok({QStringLiteral("simulate-rig"), study, path(QStringLiteral("plan")), QStringLiteral("--out"), path(QStringLiteral("measured"))});
  row.spoil(*this);
  const Outcome outcome = koopinv(QStringList{QStringLiteral("identify"), path(QStringLiteral("plan")), QStringLiteral("--measured"),
                                              path(QStringLiteral("measured")), QStringLiteral("--db"), path(QStringLiteral("runs.sqlite"))} +
                                  row.extra);
  EXPECT_EQ(outcome.exitCode, 2) << outcome.err.toStdString();
  const QString message = QString::fromLatin1(row.message).replace(QStringLiteral("{dir}"), dir.path());
  EXPECT_TRUE(outcome.err.startsWith(("koopinv: error: " + message).toUtf8())) << outcome.err.toStdString() << "\nexpected: " << message.toStdString();
  EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("runs.sqlite")))) << "a failed identification created the database";

  // docs/real-plant.md documents the message (its folder written as plan/ and measured/).
  static const QByteArray readme = fileBytes(QStringLiteral(KOOPINV_SOURCE_DIR "/docs/real-plant.md")).value();
  const QByteArray documented = QString::fromLatin1(row.message).replace(QStringLiteral("{dir}/"), QString()).toUtf8();
  EXPECT_TRUE(readme.contains(documented)) << row.name << ": docs/real-plant.md lacks `" << documented.toStdString() << "`";
}

INSTANTIATE_TEST_SUITE_P(Documented, BadMeasurementTest, ::testing::ValuesIn(kBadMeasurements),
                         [](const ::testing::TestParamInfo<BadMeasurement>& info) { return std::string(info.param.name); });

TEST_F(Rig, InterpolationIsOnlyWhenAsked) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  ok({QStringLiteral("design"), study, QStringLiteral("--out"), path(QStringLiteral("plan"))});
  ok({QStringLiteral("simulate-rig"), study, path(QStringLiteral("plan")), QStringLiteral("--out"), path(QStringLiteral("measured"))});
  replaceLine(measuredFile(*this), 1002, "10.004,0.1");  // t = 10 is missing
  EXPECT_EQ(koopinv({QStringLiteral("identify"), path(QStringLiteral("plan")), QStringLiteral("--measured"), path(QStringLiteral("measured"))}).exitCode, 2);
  const Outcome interpolated = ok({QStringLiteral("identify"), path(QStringLiteral("plan")), QStringLiteral("--measured"),
                                   path(QStringLiteral("measured")), QStringLiteral("--interpolate"), QStringLiteral("--json")});
  const QString id = QString::number(jsonObject(interpolated.out)[QStringLiteral("run_id")].toInteger());
  const QJsonObject shown = jsonObject(ok({QStringLiteral("runs"), QStringLiteral("show"), id, QStringLiteral("--json")}).out)[QStringLiteral("run")].toObject();
  EXPECT_EQ(shown[QStringLiteral("source")].toString(), QStringLiteral("measured"));
  const QJsonObject measurement = shown[QStringLiteral("measurement")].toObject();
  EXPECT_TRUE(measurement[QStringLiteral("interpolated")].toBool());
  EXPECT_EQ(measurement[QStringLiteral("files")].toArray().size(), 24);
  EXPECT_EQ(measurement[QStringLiteral("manifest")][QStringLiteral("N")].toInt(), 3);
}

TEST_F(Rig, SimulateRigAppliesOnlyThePlanOfItsStudyAndCase) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  ok({QStringLiteral("design"), study, QStringLiteral("--out"), path(QStringLiteral("plan"))});
  const Outcome otherCase = koopinv({QStringLiteral("simulate-rig"), study, path(QStringLiteral("plan")), QStringLiteral("--case"),
                                     QStringLiteral("nonexistent"), QStringLiteral("--out"), path(QStringLiteral("m"))});
  EXPECT_EQ(otherCase.exitCode, 2);
  EXPECT_TRUE(otherCase.err.contains("was designed for case 'default', got 'nonexistent'")) << otherCase.err.toStdString();
  QJsonObject changed = smallStudy();
  changed[QStringLiteral("seed")] = 9;
  const Outcome otherStudy = koopinv({QStringLiteral("simulate-rig"), writeStudy(QStringLiteral("other.json"), changed),
                                      path(QStringLiteral("plan")), QStringLiteral("--out"), path(QStringLiteral("m"))});
  EXPECT_EQ(otherStudy.exitCode, 2);
  EXPECT_TRUE(otherStudy.err.contains("the plan was designed for another version of case 'default'")) << otherStudy.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("m"))));
  const Outcome mixed = koopinv({QStringLiteral("simulate-rig"), study, QStringLiteral("--apply"), path(QStringLiteral("u.csv")),
                                 QStringLiteral("--out"), path(QStringLiteral("m"))});
  EXPECT_EQ(mixed.exitCode, 2);
  EXPECT_TRUE(mixed.err.contains("--apply: writes one file, -o FILE")) << mixed.err.toStdString();
}

TEST_F(Rig, APlanStaysValidWhenOnlyHowTheReportPresentsTheStudyChanges) {
  QJsonObject presented = smallStudy();
  presented[QStringLiteral("report")] = QJsonObject{{QStringLiteral("note"), QStringLiteral("first words")}};
  ok({QStringLiteral("design"), writeStudy(QStringLiteral("small.json"), presented), QStringLiteral("--out"), path(QStringLiteral("plan"))});
  // Another note, or none (a plan designed before studies had the member): the same experiments.
  presented[QStringLiteral("report")] = QJsonObject{{QStringLiteral("note"), QStringLiteral("other words")}};
  ok({QStringLiteral("simulate-rig"), writeStudy(QStringLiteral("renoted.json"), presented), path(QStringLiteral("plan")),
      QStringLiteral("--out"), path(QStringLiteral("m1"))});
  ok({QStringLiteral("simulate-rig"), writeStudy(QStringLiteral("plain.json"), smallStudy()), path(QStringLiteral("plan")),
      QStringLiteral("--out"), path(QStringLiteral("m2"))});
  for (const QString& name : QDir(path(QStringLiteral("m1"))).entryList(QDir::Files))
    EXPECT_EQ(fileBytes(path(QStringLiteral("m1/") + name)), fileBytes(path(QStringLiteral("m2/") + name))) << name.toStdString();
  // A change of the experiments is still refused.
  presented[QStringLiteral("seed")] = 9;
  EXPECT_EQ(koopinv({QStringLiteral("simulate-rig"), writeStudy(QStringLiteral("other.json"), presented), path(QStringLiteral("plan")),
                     QStringLiteral("--out"), path(QStringLiteral("m3"))}).exitCode, 2);
}

TEST_F(Rig, FeedforwardOfTheSampledReferenceIsFeedforwardOfTheReference) {
  // Eq. (9) on a trajectory given as samples (a CSV with its derivatives) is Eq. (9) on the
  // reference itself, bit for bit, wherever every shifted copy lies inside the samples: one
  // operatorInput, and the samples are the doubles the reference gives on the grid.
  const QString id = QString::number(identifiedOnTheRig(*this, writeStudy(QStringLiteral("small.json"), smallStudy()))[QStringLiteral("run_id")].toInteger());
  write(QStringLiteral("sine.json"), R"({"kind": "sine", "amplitude": 1, "frequency": 0.3, "phase": 0})");
  // sin(0.3 t) on the grid t_k = k 0.01, k = 0..3000, with its derivatives, each the very
  // expression core/reference.cpp evaluates (so the CSV holds the same doubles, 17 digits each).
  QByteArray csv = "t,y_d,y_d1,y_d2\n";
  for (int k = 0; k <= 3000; ++k) {
    const double angle = 0.3 * (static_cast<double>(k) * 0.01) + 0.0;
    const double values[3] = {1.0 * std::pow(0.3, 0) * std::sin(angle), 1.0 * std::pow(0.3, 1) * std::cos(angle),
                              -(1.0 * std::pow(0.3, 2)) * std::sin(angle)};
    csv += QByteArray::number(static_cast<double>(k) * 0.01, 'g', 17);
    for (const double v : values) csv += ',' + QByteArray::number(v, 'g', 17);
    csv += '\n';
  }
  write(QStringLiteral("sine.csv"), csv);
  ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("sine.json")), QStringLiteral("--span"),
      QStringLiteral("0,30"), QStringLiteral("-o"), path(QStringLiteral("from-json.csv"))});
  ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("sine.csv")), QStringLiteral("-o"),
      path(QStringLiteral("from-csv.csv"))});
  const std::vector<std::vector<double>> fromJson = rows(fileBytes(path(QStringLiteral("from-json.csv"))).value());
  const std::vector<std::vector<double>> fromCsv = rows(fileBytes(path(QStringLiteral("from-csv.csv"))).value());
  // Both start (N - 1) dt = 1 s before y_d moves, at t = -1 (grid index -100): row i is k = i - 100.
  ASSERT_EQ(fromJson.front()[0], -1.0);
  ASSERT_EQ(fromCsv.front()[0], -1.0);
  // With N = 3 and dt = 50 steps, the copies at k - d 50, d = -2..3, lie in 0..3000 for k in 150..2900.
  ASSERT_GT(fromJson.size(), 2900u + 100u);
  ASSERT_GT(fromCsv.size(), 2900u + 100u);
  for (std::size_t k = 150; k <= 2900; ++k) {
    ASSERT_EQ(fromCsv[k + 100][1], fromJson[k + 100][1]) << "t = " << fromJson[k + 100][0];
  }
  // Outside, the CSV's trajectory is held at its ends and differs from the sine.
  EXPECT_NE(fromCsv[100 + 10][1], fromJson[100 + 10][1]);
}

TEST_F(Rig, FeedforwardRunsOnUntilTheDelayedCopiesHaveSettledAndRefusesAnInfiniteSpan) {
  const QString study = writeStudy(QStringLiteral("small.json"), smallStudy());
  const QString id = QString::number(identifiedOnTheRig(*this, study)[QStringLiteral("run_id")].toInteger());
  // A ramp that ends with the file at t = 5.7: u keeps changing for N dt = 1.5 s after it.
  QByteArray ramp = "t,y_d,y_d1,y_d2\n";
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.7 + 0.01 * k;
    ramp += QByteArray::number(t, 'g', 17) + ',' + QByteArray::number(0.1 * (t - 0.7), 'g', 17) + ",0.1,0\n";
  }
  write(QStringLiteral("ramp.csv"), ramp);
  ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("ramp.csv")), QStringLiteral("-o"),
      path(QStringLiteral("u.csv"))});
  const QByteArray text = fileBytes(path(QStringLiteral("u.csv"))).value();
  EXPECT_TRUE(text.contains("\n5.7,")) << "the file's own times are kept";
  EXPECT_TRUE(text.contains("\n7.2,")) << "u runs N dt = 1.5 s past the file's end";
  EXPECT_FALSE(text.contains("7.21,"));
  const std::vector<std::vector<double>> u = rows(text);
  EXPECT_NE(u[u.size() - 151][1], u.back()[1]);  // still moving after the file's end
  // The same ramp followed by 3 s of its held end, written out: u at t = 7.2 is the same, so
  // the input written stops exactly where holding the last value becomes right.
  QByteArray held = ramp;
  for (int k = 1; k <= 300; ++k) held += QByteArray::number(5.7 + 0.01 * k, 'g', 17) + ",0.5,0,0\n";
  write(QStringLiteral("held.csv"), held);
  ok({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("held.csv")), QStringLiteral("-o"),
      path(QStringLiteral("uh.csv"))});
  const std::vector<std::vector<double>> uh = rows(fileBytes(path(QStringLiteral("uh.csv"))).value());
  ASSERT_GT(uh.size(), u.size());
  EXPECT_EQ(uh[u.size() - 1][1], u.back()[1]);
  EXPECT_EQ(uh[u.size()][1], u.back()[1]);  // and it stays there
  write(QStringLiteral("sine.json"), R"({"kind": "sine", "amplitude": 1, "frequency": 0.3})");
  const Outcome infinite = koopinv({QStringLiteral("feedforward"), id, QStringLiteral("--reference"), path(QStringLiteral("sine.json")),
                                    QStringLiteral("--span"), QStringLiteral("0,inf"), QStringLiteral("-o"), path(QStringLiteral("v.csv"))});
  EXPECT_EQ(infinite.exitCode, 2);
  EXPECT_TRUE(infinite.err.contains("--span: expected finite A,B with A < B, got '0,inf'")) << infinite.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("v.csv"))));
}

TEST_F(Rig, DesignNeedsOneIdentifiableCase) {
  const Outcome many = koopinv({QStringLiteral("design"), QStringLiteral("generalization"), QStringLiteral("--out"), path(QStringLiteral("p"))});
  EXPECT_EQ(many.exitCode, 2);
  EXPECT_TRUE(many.err.contains("--case: 'generalization' has 7 koopman cases; choose one with --case LABEL")) << many.err.toStdString();
  const Outcome baseline = koopinv({QStringLiteral("design"), QStringLiteral("generalization"), QStringLiteral("--case"),
                                    QStringLiteral("stable inverse"), QStringLiteral("--out"), path(QStringLiteral("p"))});
  EXPECT_EQ(baseline.exitCode, 2);
  EXPECT_TRUE(baseline.err.contains("is the model-based baseline stable-inverse, which identifies nothing")) << baseline.err.toStdString();
  const Outcome sweep = koopinv({QStringLiteral("design"), QStringLiteral("paper-sweep"), QStringLiteral("--out"), path(QStringLiteral("p"))});
  EXPECT_EQ(sweep.exitCode, 2);
  EXPECT_TRUE(sweep.err.contains("is a sweep of 260 cases")) << sweep.err.toStdString();
  EXPECT_FALSE(QFileInfo::exists(path(QStringLiteral("p"))));
  ok({QStringLiteral("design"), QStringLiteral("generalization"), QStringLiteral("--case"), QStringLiteral("multisine shifted"),
      QStringLiteral("--out"), path(QStringLiteral("p"))});
  EXPECT_EQ(QDir(path(QStringLiteral("p"))).entryList({QStringLiteral("*.csv")}).size(), 3);
}

}  // namespace
