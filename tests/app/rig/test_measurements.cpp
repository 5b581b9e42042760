// SPDX-License-Identifier: GPL-3.0-or-later
// What a rig recorded, read back (app/rig/measurements.h, trajectory.h): a column at the grid
// times, exactly or interpolated, and what is refused with the file and line; a desired
// trajectory from a CSV file with its derivatives or with estimated ones.

#include <cmath>

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include "app/rig/csv_table.h"
#include "app/rig/measurements.h"
#include "app/rig/trajectory.h"
#include "common/errors.h"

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
