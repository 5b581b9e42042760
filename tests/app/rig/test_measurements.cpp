// SPDX-License-Identifier: GPL-3.0-or-later
// What a rig recorded, read back (app/rig/measurements.h, trajectory.h): a column at the grid
// times, exactly or interpolated, and what is refused with the file and line; a desired
// trajectory from a CSV file with its derivatives or with estimated ones.

#include <cmath>

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QTemporaryDir>

#include "app/rig/csv_table.h"
#include "app/rig/measurements.h"
#include "app/rig/plan.h"
#include "app/rig/trajectory.h"
#include "app/study/study_file.h"
#include "common/errors.h"
#include "core/work_pool.h"

namespace koopinv::app {
namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

CsvTable table(const QByteArray& text) { return parseCsv(text, "y.csv", {"t", "y"}); }

TEST(Measurements, ValuesAreReadAtTheGridTimesExactlyOrInterpolated) {
  // Samples every 0.02 s; the grid of step 0.01 asks for t = 0.02 (on a sample) and 0.03 (between).
  const CsvTable recorded = table("t,y\n0,0\n0.02,2\n0.04,6\n");
  const Eigen::RowVectorXd exact = valuesAt(recorded, "y", {0, 2, 4}, 0.01, false);
  EXPECT_EQ(exact, (Eigen::RowVectorXd(3) << 0.0, 2.0, 6.0).finished());
  // Halfway between 2 and 6; the weight (t - t_a) / (t_b - t_a) of decimal times is off by a few
  // ulps, so 1e-14 of a value of size 4.
  EXPECT_NEAR(valuesAt(recorded, "y", {3}, 0.01, true)(0), 4.0, 1e-14);
  EXPECT_EQ(errorOf([&] { valuesAt(recorded, "y", {3}, 0.01, false); }),
            "y.csv: no sample at t = 0.03, which the identification reads (the nearest are t = 0.02 and 0.04); "
            "record on the plan's grid, or pass --interpolate to interpolate linearly");
  EXPECT_EQ(errorOf([&] { valuesAt(recorded, "y", {5}, 0.01, true); }),
            "y.csv: no sample at t = 0.05, which the identification reads (the file covers [0, 0.04]; the plan reads from 0.05 to 0.05)");
  // A time a little off the grid (round-off of a hand-made file) still matches.
  EXPECT_EQ(valuesAt(table("t,y\n0,1\n0.0100000000001,3\n"), "y", {1}, 0.01, false)(0), 3.0);
  EXPECT_EQ(errorOf([&] { valuesAt(table("t,y\n0,1\n0.02,2\n0.01,3\n"), "y", {0}, 0.01, false); }),
            "y.csv:4: expected times increasing, got t = 0.01 after 0.02");
}

TEST(Measurements, AGridIsUniformFromItsFirstTime) {
  EXPECT_EQ(checkedGrid(table("t,y\n1,0\n1.01,0\n1.02,0\n"), 0.01), (std::vector<double>{1.0, 1.01, 1.02}));
  EXPECT_EQ(errorOf([&] { checkedGrid(table("t,y\n0,0\n0.01,0\n0.03,0\n"), 0.01); }),
            "y.csv:4: expected t = 0.02 (a uniform grid of simulation.step = 0.01 s), got 0.03");
}

/// A plan of a small study (N = 3: 8 experiments, 3 repetitions) in a temporary folder, and
/// measured files for it written here: y = sin(k e / 100) + m / 1000 on the plan's grid.
class MeasuredPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    const QByteArray study = R"({
      "name": "small", "seed": 5,
      "plant": {"numerator": [1, 1, -2], "denominator": [1, 3.5, 5.5, 4, 1], "G": "input"},
      "relative_degree": 2,
      "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.3, "phase": 0},
      "operator": {"N": 3, "dt": 0.5},
      "identification": {"samples": {"first": 10, "step": 0.25, "count": 40}, "repetitions": 3},
      "tracking": {"horizon": 30, "window": [10, 30]}
    })";
    writePlan(dir_.filePath("plan"), parseStudy(study, "small.json"), 0);
    plan_ = readPlan(dir_.filePath("plan"), true);
    QDir().mkpath(measured());
    const ExperimentPlan& p = plan_.experiments;
    for (int m = 1; m <= p.repetitions; ++m)
      for (int e = 1; e <= p.experiments(); ++e) {
        std::vector<double> t, y;
        for (Eigen::Index k = 0; k <= p.lastStep(); ++k) {
          t.push_back(gridTime(k, p.step));
          y.push_back(std::sin(static_cast<double>(k * e) / 100.0) + m / 1000.0);
        }
        write(e, m, csvText({"t", "y"}, {t, y}));
      }
  }
  QString measured() const { return dir_.filePath("measured"); }
  QString path(int e, int m) const { return QDir(measured()).filePath(measuredFile(e, plan_.experiments.experiments(), m)); }
  void write(int e, int m, const QByteArray& text) const {
    QFile file(path(e, m));
    ASSERT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(text);
  }
  /// The readings of every repetition read one after the other, or the first problem.
  std::vector<Eigen::MatrixXd> oneByOne(QJsonArray& files, std::string& error) const {
    std::vector<Eigen::MatrixXd> readings;
    error = errorOf([&] {
      for (int m = 1; m <= plan_.experiments.repetitions; ++m) readings.push_back(measuredReadings(plan_, measured(), m, false, files));
    });
    return readings;
  }

  QTemporaryDir dir_;
  Plan plan_;
};

TEST_F(MeasuredPlan, FilesReadOnSeveralThreadsGiveTheReadingsOfOneThreadBitForBit) {
  QJsonArray expectedFiles;
  std::string error;
  const std::vector<Eigen::MatrixXd> expected = oneByOne(expectedFiles, error);
  ASSERT_EQ(error, "no error");
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(expectedFiles.size(), 24);
  for (const int threads : {1, 2, 3}) {
    WorkPool pool(threads);
    QJsonArray files;
    const std::vector<Eigen::MatrixXd> readings = allMeasuredReadings(plan_, measured(), false, files, &pool);
    ASSERT_EQ(readings.size(), expected.size());
    for (std::size_t m = 0; m < readings.size(); ++m) EXPECT_EQ(readings[m], expected[m]) << threads << " threads, repetition " << m + 1;
    EXPECT_EQ(files, expectedFiles) << threads << " threads";
  }
}

TEST_F(MeasuredPlan, OfSeveralBadFilesTheFirstInTheOrderOfReadingIsTold) {
  // Repetition 2 before 3; in repetition 2, experiment 1 before 4. Each problem of its own kind.
  write(2, 3, "t,y\n0,abc\n");
  QFile::remove(path(4, 2));
  write(1, 2, "t,y\n0,0\n0.02,0\n0.01,0\n");
  QJsonArray files;
  std::string expected;
  oneByOne(files, expected);
  EXPECT_EQ(expected, path(1, 2).toStdString() + ":4: expected times increasing, got t = 0.01 after 0.02");
  for (const int threads : {1, 2, 3})
    for (int again = 0; again < 5; ++again) {
      WorkPool pool(threads);
      QJsonArray ignored;
      EXPECT_EQ(errorOf([&] { allMeasuredReadings(plan_, measured(), false, ignored, &pool); }), expected) << threads << " threads";
    }
  EXPECT_EQ(errorOf([&] { allMeasuredReadings(plan_, measured(), false, files, nullptr); }), expected);
}

class Trajectories : public ::testing::Test {
 protected:
  QString write(const QString& name, const QByteArray& text) {
    const QString path = dir_.filePath(name);
    QFile file(path);
    EXPECT_TRUE(file.open(QIODevice::WriteOnly));
    file.write(text);
    return path;
  }
  QTemporaryDir dir_;
};

TEST_F(Trajectories, DerivativeColumnsAreReadAndMissingOnesEstimated) {
  // y_d = t^2 on [0, 1] every 0.01 s: y_d' = 2 t, y_d'' = 2.
  QByteArray exact = "t,y_d,y_d1,y_d2\n", plain = "t,y_d\n";
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    exact += QByteArray::number(t, 'g', 17) + ',' + QByteArray::number(t * t, 'g', 17) + ',' + QByteArray::number(2 * t, 'g', 17) + ",2\n";
    plain += QByteArray::number(t, 'g', 17) + ',' + QByteArray::number(t * t, 'g', 17) + '\n';
  }
  const Trajectory read = csvTrajectory(write("exact.csv", exact), 2, 0.5);
  EXPECT_TRUE(read.warning.isEmpty());
  ASSERT_EQ(read.values.rows(), 3);
  ASSERT_EQ(read.values.cols(), 101);
  EXPECT_EQ(read.values(1, 50), 1.0);
  EXPECT_EQ(read.values(2, 50), 2.0);
  EXPECT_EQ(read.first, 0.0);
  EXPECT_NEAR(read.step, 0.01, 1e-15);  // (1 - 0) / 100, rounded
  EXPECT_EQ(read.moves, 0.0);  // y_d leaves its first value at once

  const Trajectory estimated = csvTrajectory(write("plain.csv", plain), 2, 0.5);
  EXPECT_TRUE(estimated.warning.contains("Savitzky-Golay")) << estimated.warning.toStdString();
  // Away from the ends the filter is exact for a quadratic (degree 3 over 11 samples); 1e-9
  // allows the round-off of a filter applied to values of size 1 divided by step^2 = 1e-4.
  EXPECT_NEAR(estimated.values(1, 50), 1.0, 1e-9);
  EXPECT_NEAR(estimated.values(2, 50), 2.0, 1e-9);
}

TEST_F(Trajectories, WhatCannotBeTrackedIsRefusedNamingTheFile) {
  const QString some = write("some.csv", "t,y_d,y_d1\n0,0,0\n0.01,0,0\n");
  EXPECT_EQ(errorOf([&] { csvTrajectory(some, 2, 0.5); }),
            some.toStdString() + ":1: expected all of the derivative columns y_d1,y_d2 or none, got t,y_d,y_d1 without y_d2");
  const QString coarse = write("coarse.csv", "t,y_d\n0,0\n0.3,1\n0.6,1\n");
  EXPECT_EQ(errorOf([&] { csvTrajectory(coarse, 1, 0.5); }),
            coarse.toStdString() + ": expected a time step that divides dt = 0.5 (the operator's shift), got 0.3");
  const QString one = write("one.csv", "t,y_d\n0,0\n");
  EXPECT_EQ(errorOf([&] { csvTrajectory(one, 1, 0.5); }), one.toStdString() + ": expected at least two samples of y_d, got 1");
}

}  // namespace
}  // namespace koopinv::app
