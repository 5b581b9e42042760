// SPDX-License-Identifier: GPL-3.0-or-later
// The built-in studies (app/study/builtin_studies.h): their names, the alias, and the paper's
// numbers in each.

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

// ---- Built-in studies

TEST(BuiltinStudies, NamesAreSortedAndTheAliasExpands) {
  EXPECT_EQ(builtinStudyNames(),
            QStringList({"generalization", "generalization-n40", "noise-sweep", "paper-disturbed",
                         "paper-monte-carlo", "paper-nominal", "paper-sweep", "template-transfer-function"}));
  EXPECT_EQ(expandStudyName("paper"),
            QStringList({"paper-nominal", "paper-disturbed", "paper-monte-carlo"}));
  EXPECT_EQ(expandStudyName("paper-nominal"), QStringList({"paper-nominal"}));
  EXPECT_EQ(expandStudyName("my.json"), QStringList({"my.json"}));
  EXPECT_FALSE(builtinStudyText("paper").has_value());
  EXPECT_FALSE(builtinStudyText("../studies/paper-nominal").has_value());
}

TEST(BuiltinStudies, EachParsesWithoutWarnings) {
  for (const QString& name : builtinStudyNames()) {
    SCOPED_TRACE(name.toStdString());
    const LoadedStudy loaded = loadStudy(name);
    EXPECT_EQ(loaded.study.name, name.toStdString());
    EXPECT_EQ(loaded.source, "built-in");
    EXPECT_TRUE(loaded.warnings.empty());
    EXPECT_FALSE(loaded.study.description.empty());
  }
}

TEST(BuiltinStudies, PaperDisturbedHasThePapersNumbers) {
  const Study study = loadStudy("paper-disturbed").study;
  EXPECT_EQ(study.seed, 1u);
  ASSERT_EQ(study.cases.size(), 1u);
  const CaseSpec& c = study.cases[0];
  EXPECT_EQ(c.label, "default");
  EXPECT_EQ(c.plant.A, paperA());
  EXPECT_EQ(c.plant.B, kLastUnit);
  EXPECT_EQ(c.plant.C, kPaperC);
  EXPECT_EQ(c.plant.G, kLastUnit);
  EXPECT_EQ(c.plant.x0, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(c.relativeDegree, 2);
  EXPECT_EQ(c.reference.kind, ReferenceKind::sine);
  ASSERT_EQ(c.reference.components.size(), 1u);
  EXPECT_EQ(c.reference.components[0].amplitude, 1.0);
  EXPECT_EQ(c.reference.components[0].frequency, 0.1);
  EXPECT_EQ(c.reference.components[0].phase, 0.0);
  EXPECT_EQ(c.op.N, 20);
  EXPECT_EQ(c.op.dt, 0.5);
  EXPECT_EQ(c.simulation.step, 0.01);
  EXPECT_EQ(c.simulation.identifyWith, Hold::foh);
  EXPECT_EQ(c.simulation.trackWith, Hold::foh);
  EXPECT_EQ(c.identification.samples.first, 50.5);
  EXPECT_EQ(c.identification.samples.step, 0.5);
  EXPECT_EQ(c.identification.samples.count, 100);
  EXPECT_EQ(c.identification.samples.last(), 100.0);
  EXPECT_EQ(c.identification.repetitions, 1);
  expectSameDisturbance(c.identification.disturbance, {0.05, 0.05, 0.01});
  EXPECT_EQ(c.identification.rankThreshold, 1e-8);
  EXPECT_EQ(c.tracking.horizon, 100.0);
  EXPECT_EQ(c.tracking.divergenceBound, 1e6);
  expectSameDisturbance(c.tracking.disturbance, {0.05, 0.05, 0.01});
  EXPECT_EQ(c.tracking.windowBegin, 50.5);
  EXPECT_EQ(c.tracking.windowEnd, 100.0);
}

TEST(BuiltinStudies, PaperNominalHasNoDisturbance) {
  const Study study = loadStudy("paper-nominal").study;
  ASSERT_EQ(study.cases.size(), 1u);
  EXPECT_FALSE(study.cases[0].identification.disturbance.active());
  EXPECT_FALSE(study.cases[0].tracking.disturbance.active());
  EXPECT_EQ(study.cases[0].plant.A, paperA());
}

TEST(BuiltinStudies, PaperMonteCarloHasThreeRepetitionCounts) {
  const Study study = loadStudy("paper-monte-carlo").study;
  ASSERT_EQ(study.cases.size(), 3u);
  const std::vector<std::string> labels = {"M=1", "M=5", "M=10"};
  const std::vector<int> repetitions = {1, 5, 10};
  for (std::size_t i = 0; i < 3; ++i) {
    const CaseSpec& c = study.cases[i];
    EXPECT_EQ(c.label, labels[i]);
    EXPECT_EQ(c.identification.repetitions, repetitions[i]);
    expectSameDisturbance(c.identification.disturbance, {0.2, 0.2, 0.01});
    EXPECT_FALSE(c.tracking.disturbance.active());
    EXPECT_EQ(c.plant.G, kLastUnit);
    EXPECT_EQ(c.identification.samples.count, 100);
  }
}

// The template gives the paper's plant as numerator and denominator: its controllable canonical
// form is the paper's A, B, C exactly (the denominator is monic, so no coefficient is rounded),
// and with "G": "input" the paper's G.
TEST(BuiltinStudies, TheTransferFunctionTemplateIsThePapersPlant) {
  const Study nominal = loadStudy("paper-nominal").study;
  const Study study = loadStudy("template-transfer-function").study;
  ASSERT_EQ(study.cases.size(), 1u);
  const CaseSpec& c = study.cases[0];
  EXPECT_EQ(c.plant.A, paperA());
  EXPECT_EQ(c.plant.B, kLastUnit);
  EXPECT_EQ(c.plant.C, kPaperC);
  EXPECT_EQ(c.plant.G, kLastUnit);
  expectSameCase(c, nominal.cases[0]);
  EXPECT_EQ(study.seed, nominal.seed);
  const QJsonObject plant = builtinJson("template-transfer-function")["plant"].toObject();
  EXPECT_TRUE(plant.contains("numerator"));
  EXPECT_FALSE(plant.contains("A"));
  EXPECT_TRUE(QString::fromStdString(study.description).contains("koopinv studies show template-transfer-function > mine.json"));
}

}  // namespace
}  // namespace koopinv::app
