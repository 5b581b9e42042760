// SPDX-License-Identifier: GPL-3.0-or-later
// How a case overrides its study (app/study/case_merge.h): objects merge key by key, arrays
// and scalars replace.

#include <string>

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "tests/app/study/study_test_support.h"

namespace koopinv::app {
namespace {

using namespace testing;

// ---- Cases

TEST(Cases, ObjectsMergeKeyByKeyAndArraysReplace) {
  const QJsonObject document = with(paperDisturbed(), "cases", json(R"([
    {"label": "merge", "identification": {"samples": {"count": 50}},
     "tracking": {"window": [60, 90]}, "plant": {"x0": [1, 0, 0, 0]}}
  ])"));
  const CaseSpec c = parse(document).study.cases.at(0);
  EXPECT_EQ(c.identification.samples.count, 50);
  EXPECT_EQ(c.identification.samples.first, 50.5);  // kept from the study
  EXPECT_EQ(c.identification.samples.step, 0.5);
  EXPECT_EQ(c.identification.disturbance.w, 0.05);
  EXPECT_EQ(c.tracking.windowBegin, 60.0);
  EXPECT_EQ(c.tracking.windowEnd, 90.0);
  EXPECT_EQ(c.tracking.horizon, 100.0);
  EXPECT_EQ(c.plant.x0, Eigen::VectorXd::Unit(4, 0));
  EXPECT_EQ(c.plant.A, paperA());
}

TEST(Cases, AnArrayOverrideReplacesTheWholeArray) {
  // A shorter A replaces all of A; B of the study then no longer fits, and B did not come
  // from the case.
  const QJsonObject document =
      with(paperDisturbed(), "cases", json(R"([{"label": "small", "plant": {"A": [[-1]]}}])"));
  EXPECT_EQ(errorOf(document),
            "plant.B: expected an array of 1 numbers, got [0,0,0,1] (in cases[0])");
}

}  // namespace
}  // namespace koopinv::app
