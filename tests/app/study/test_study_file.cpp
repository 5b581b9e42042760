// SPDX-License-Identifier: GPL-3.0-or-later
// Study files (app/study/study_file.h, case_reader.h): defaults and the resolved document,
// training and test references, seeds, plants, and what is refused beside the table of bad inputs.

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

// ---- Defaults and the resolved document

TEST(Resolved, FillsEveryDefault) {
  const LoadedStudy loaded = parse(minimalStudy());
  const QJsonObject& r = loaded.resolved;
  EXPECT_EQ(r["description"], QJsonValue(""));
  EXPECT_EQ(r["seed"], QJsonValue(1));
  EXPECT_EQ(r["plant"]["G"], json("[0,0,0,0]"));
  EXPECT_EQ(r["plant"]["x0"], json("[0,0,0,0]"));
  EXPECT_EQ(r["plant"]["numerator"], json("[1,1,-2]"));
  EXPECT_EQ(r["reference"]["phase"], QJsonValue(0));
  EXPECT_EQ(r["simulation"],
            json(R"({"step": 0.01, "identify_with": "foh", "track_with": "foh"})"));
  EXPECT_EQ(r["identification"]["repetitions"], QJsonValue(1));
  EXPECT_EQ(r["identification"]["rank_threshold"], QJsonValue(1e-8));
  EXPECT_EQ(r["identification"]["disturbance"], json(R"({"w": 0, "h": 0, "hold": 0.01})"));
  EXPECT_EQ(r["tracking"]["divergence_bound"], QJsonValue(1e6));
  EXPECT_EQ(r["tracking"]["disturbance"], json(R"({"w": 0, "h": 0, "hold": 0.01})"));
  EXPECT_EQ(r["tracking"]["window"], json("[50.5, 100]"));
  EXPECT_EQ(r["cases"], json(R"([{"label": "default"}])"));
  const CaseSpec& c = loaded.study.cases.at(0);
  EXPECT_EQ(c.tracking.windowBegin, 50.5);
  EXPECT_EQ(c.tracking.windowEnd, 100.0);
  EXPECT_EQ(c.identification.rankThreshold, 1e-8);
  EXPECT_EQ(loaded.study.seed, 1u);
}

TEST(Resolved, ReparsesToTheSameStudy) {
  QJsonObject withCases = minimalStudy();
  withCases["reference"] = json(R"({"kind": "multisine", "components": [
      {"amplitude": 1, "frequency": 0.1}, {"amplitude": 0.5, "frequency": 0.2, "phase": 1}]})");
  withCases["cases"] = json(R"([
    {"label": "short"},
    {"label": "long", "tracking": {"horizon": 150}, "identification": {"repetitions": 3}},
    {"label": "third order", "relative_degree": 1,
     "plant": {"numerator": [1, -1, 0.5], "denominator": [1, 3, 3, 1]}}
  ])");
  std::vector<QJsonObject> documents = {withCases};
  for (const QString& name : builtinStudyNames()) documents.push_back(builtinJson(name));
  for (const QJsonObject& document : documents) {
    SCOPED_TRACE(document["name"].toString().toStdString());
    const LoadedStudy first = parse(document);
    const LoadedStudy again = parse(first.resolved);
    expectSameStudy(first.study, again.study);
    EXPECT_EQ(again.resolved, first.resolved);
  }
  // The derived defaults of a case (window from its horizon, G and x0 of its order) survive.
  const Study study = parse(withCases).study;
  EXPECT_EQ(study.cases.at(1).tracking.windowEnd, 150.0);
  EXPECT_EQ(study.cases.at(2).plant.x0, Eigen::VectorXd::Zero(3));
}

// ---- Beyond the paper: methods, designs, regularisation, test references

TEST(StudyFile, TheTrainingReferenceDefaultsToTheStudysAndIsWrittenOut) {
  const LoadedStudy loaded = parse(minimalStudy());
  const CaseSpec& c = loaded.study.cases.at(0);
  EXPECT_FALSE(c.identification.reference.has_value());
  EXPECT_EQ(loaded.resolved["identification"]["reference"], loaded.resolved["reference"]);
  EXPECT_EQ(loaded.resolved["identification"]["design"], QJsonValue("per-basis"));
  EXPECT_EQ(loaded.resolved["identification"]["regularisation"], json(R"({"kind": "none"})"));
  EXPECT_EQ(loaded.resolved["method"], QJsonValue("koopman"));
  EXPECT_FALSE(loaded.resolved["tracking"].toObject().contains("references"));
  ASSERT_EQ(testReferences(c).size(), 1u);
  EXPECT_EQ(testReferences(c).front().label, "");
  EXPECT_EQ(entryLabel(c, testReferences(c).front()), "default");
}

TEST(StudyFile, TestReferencesTakeTheTrackingWindowUnlessTheyGiveTheirOwn) {
  const LoadedStudy loaded = parse(with(minimalStudy(), "tracking.references", json(R"([
    {"label": "step", "reference": {"kind": "smooth-step", "from": 0, "to": 1, "start": 40, "end": 50}, "window": [0, 100]},
    {"label": "slow sine", "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.05}}])")));
  const std::vector<TestReference> tests = testReferences(loaded.study.cases.at(0));
  ASSERT_EQ(tests.size(), 2u);
  EXPECT_EQ(tests[0].windowBegin, 0.0);
  EXPECT_EQ(tests[1].windowBegin, 50.5);  // the default window: from the first sample
  EXPECT_EQ(tests[1].windowEnd, 100.0);
  EXPECT_EQ(entryLabel(loaded.study.cases.at(0), tests[1]), "default / slow sine");
  EXPECT_EQ(tests[0].reference.smoothness, 3);  // q = max(3, r)
}

TEST(StudyFile, ShortTrainingBandAndNeedlessDerivativesAreWarnedAbout) {
  QJsonObject study = with(minimalStudy(), "identification.reference",
                           json(R"({"kind": "schroeder-multisine", "band": [0.02, 3], "tones": 20, "amplitude": 0.1})"));
  study = with(study, "identification.derivatives", QJsonValue("finite-difference"));
  const LoadedStudy loaded = parse(study);
  ASSERT_EQ(loaded.warnings.size(), 2u);
  EXPECT_EQ(loaded.warnings[0], "identification.derivatives: applies to the shifted design only; ignored with design per-basis");
  EXPECT_EQ(loaded.warnings[1], "identification.reference.band: the training band ends at 3 rad/s, short of pi/dt = 6.283 "
                                "rad/s; K then depends strongly on identification.rank_threshold");
  // A band that reaches pi/dt is not warned about, nor is a baseline's (it trains nothing).
  EXPECT_TRUE(parse(with(with(minimalStudy(), "identification.reference",
                              json(R"({"kind": "schroeder-multisine", "band": [0.02, 6], "tones": 20, "amplitude": 0.1})")),
                         "identification.design", QJsonValue("per-basis"))).warnings.empty());
  EXPECT_EQ(parse(with(study, "method", QJsonValue("stable-inverse"))).warnings.size(), 0u);
}

TEST(StudyFile, NoisyFiniteDifferencesAreWarnedAbout) {
  QJsonObject study = with(minimalStudy(), "identification", json(R"({"samples": {"first": 50.5, "step": 0.5, "count": 20},
    "design": "shifted", "settle": 30, "derivatives": "finite-difference", "disturbance": {"w": 0.05, "h": 0.05}})"));
  const LoadedStudy loaded = parse(study);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_TRUE(QString::fromStdString(loaded.warnings[0]).startsWith("identification.derivatives: finite differences of a noisy response"));
  EXPECT_EQ(loaded.study.cases.at(0).identification.derivatives, DerivativeSource::finite_difference);
  EXPECT_EQ(loaded.resolved["identification"]["settle"], QJsonValue(30));
}

TEST(StudyFile, SeedsListOneRunPerSeed) {
  QJsonObject study = minimalStudy();
  study["seeds"] = json("[3, 1, 7]");
  const LoadedStudy loaded = parse(study);
  EXPECT_EQ(loaded.study.seeds, (std::vector<std::uint64_t>{3, 1, 7}));
  EXPECT_EQ(loaded.study.seed, 3u);
  EXPECT_EQ(loaded.resolved["seeds"], json("[3, 1, 7]"));
  EXPECT_FALSE(loaded.resolved.contains("seed"));
  study["seeds"] = json("[3, 3]");
  EXPECT_EQ(errorOf(QJsonDocument(study).toJson()), "seeds[1]: expected a seed not listed before, got 3");
}

// ---- Plants

TEST(Plant, TransferFunctionGivesThePapersStateSpace) {
  const CaseSpec c = parse(minimalStudy()).study.cases.at(0);
  EXPECT_EQ(c.plant.A, paperA());
  EXPECT_EQ(c.plant.B, kLastUnit);
  EXPECT_EQ(c.plant.C, kPaperC);
  EXPECT_EQ(c.plant.G, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(c.plant.x0, Eigen::VectorXd::Zero(4));
}

TEST(Plant, GInputMeansGEqualsB) {
  const LoadedStudy loaded = parse(with(minimalStudy(), "plant.G", "input"));
  const Plant& plant = loaded.study.cases.at(0).plant;
  EXPECT_EQ(plant.G, plant.B);
  EXPECT_EQ(plant.G, kLastUnit);
  EXPECT_EQ(loaded.resolved["plant"]["G"], QJsonValue("input"));
}

TEST(Plant, ZeroOnTheImaginaryAxisIsRejected) {
  // C = (0 1 1 0): numerator s^2 + s, a zero at the origin (computed up to round-off, so the
  // printed location is not checked).
  const std::string message = errorOf(with(paperDisturbed(), "plant.C", json("[0, 1, 1, 0]")));
  EXPECT_EQ(message.rfind("plant: expected no zero on the imaginary axis, got a zero at ", 0), 0u)
      << message;
}

TEST(Plant, MinimumPhaseGivesAWarningAndNoError) {
  QJsonObject document = with(minimalStudy(), "plant.numerator", json("[1, 1]"));
  document = with(document, "relative_degree", 3);
  const LoadedStudy loaded = parse(document);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_EQ(loaded.warnings[0],
            "plant: the plant has no right-half-plane zero: it is minimum phase, and a causal "
            "inverse would do; the method is not needed");
  EXPECT_TRUE(parse(minimalStudy()).warnings.empty());
}

TEST(BadStudyFile, BaseStudyIsValidatedBeforeTheCases) {
  // The study's own N is invalid; the case that would fix it does not hide the error.
  QJsonObject document = with(paperDisturbed(), "operator.N", 0);
  document = with(document, "cases", json(R"([{"label": "a", "operator": {"N": 10}}])"));
  EXPECT_EQ(errorOf(document), "operator.N: expected a positive integer, got 0");
}

TEST(BadStudyFile, DefaultWindowIsEmpty) {
  const QJsonObject withoutWindow =
      with(paperDisturbed(), "tracking.window", QJsonValue::Undefined);
  const QJsonObject document = with(withoutWindow, "tracking.horizon", 40);
  EXPECT_EQ(errorOf(document),
            "tracking.horizon: expected a number greater than identification.samples.first "
            "(50.5), where the default window begins, got 40");
}

TEST(BadStudyFile, InvalidJson) {
  EXPECT_EQ(errorOf(R"({"name": "x",})"),
            "test.json: not valid JSON at line 1, column 15: object is missing after a comma (a comma after the last member?)");
  EXPECT_EQ(errorOf(""), "test.json: not valid JSON at line 1, column 1: illegal value");
  EXPECT_EQ(errorOf(R"({"seed": 1e999})"), "test.json: not valid JSON at line 1, column 15: illegal number");
  // A missing comma is noticed at the next member, on the next line: the line before is named.
  EXPECT_EQ(errorOf("{\n  \"name\": \"x\",\n  \"seed\": 3\n  \"plant\": {}\n}\n"),
            "test.json: not valid JSON at line 4, column 4: unterminated object (a missing comma at the end of line 3?)");
  EXPECT_EQ(errorOf("{\n  \"name\": \"x\"\n"), "test.json: not valid JSON at line 3, column 1: unterminated object (a missing } or ] at the end?)");
}

// Qt keeps the last of two equal keys; the study file is refused instead, naming the object,
// the key and both places.
TEST(BadStudyFile, DuplicateKeys) {
  EXPECT_EQ(errorOf("{\n  \"name\": \"x\",\n  \"plant\": {\n    \"A\": [[-1]],\n    \"B\": [1],\n    \"A\": [[-2]]\n  }\n}\n"),
            "test.json: plant: duplicate key \"A\" at line 6, column 5 (the first at line 4, column 5)");
  EXPECT_EQ(errorOf(R"({"name": "x", "seed": 1, "name": "y"})"),
            "test.json: duplicate key \"name\" at line 1, column 26 (the first at line 1, column 2)");
  EXPECT_EQ(errorOf(R"({"cases": [{"label": "a"}, {"label": "b", "label": "c"}]})"),
            "test.json: cases[1]: duplicate key \"label\" at line 1, column 43 (the first at line 1, column 29)");
  // Checked before anything else: a study that is wrong in other ways too names its duplicate.
  EXPECT_EQ(errorOf(R"({"nme": 1, "nme": 2})"), "test.json: duplicate key \"nme\" at line 1, column 12 (the first at line 1, column 2)");
  // Equal once decoded.
  EXPECT_EQ(errorOf(R"({"plant": {"x0": [0], "x\u0030": [1]}})"),
            "test.json: plant: duplicate key \"x0\" at line 1, column 23 (the first at line 1, column 12)");
  // Equal keys in different objects, or in strings, are no duplicates.
  QJsonObject study = paperDisturbed();
  study.insert("description", R"({"name": 1, "name": 2})");
  EXPECT_EQ(errorOf(study), "no error");
}

TEST(BadStudyFile, UnknownKeysNameTheClosestKnownKey) {
  EXPECT_EQ(errorOf(with(paperDisturbed(), "identification.sample", json("{}"))),
            "identification.sample: unknown key; did you mean \"samples\"? (expected one of reference, design, settle, derivatives, "
            "samples, repetitions, disturbance, rank_threshold, regularisation)");
  EXPECT_EQ(errorOf(with(paperDisturbed(), "simulation.Identify-With", json(R"("foh")"))),
            "simulation.Identify-With: unknown key; did you mean \"identify_with\"? (expected one of step, identify_with, track_with)");
  EXPECT_EQ(errorOf(with(paperDisturbed(), "identification.samples.frist", json("50"))),
            "identification.samples.frist: unknown key; did you mean \"first\"? (expected one of first, step, count)");
  // Nothing close: no suggestion.
  EXPECT_EQ(errorOf(with(paperDisturbed(), "operator.T", json("10"))), "operator.T: unknown key (expected one of N, dt)");
  QJsonObject study = paperDisturbed();
  study.insert("sweep", json(R"({"operatr.N": [10, 20]})"));
  EXPECT_EQ(errorOf(study),
            "sweep[\"operatr.N\"]: expected a case field such as operator.N (one of method, plant, relative_degree, reference, operator, "
            "simulation, identification, tracking, then its keys), got \"operatr.N\"; did you mean \"operator.N\"?");
}

// "$schema" names the JSON Schema an editor checks the file with: accepted at the top level
// and no part of the study.
TEST(StudyFile, ASchemaKeyIsAcceptedAndIgnored) {
  QJsonObject study = paperDisturbed();
  study.insert("$schema", "../assets/study.schema.json");
  const LoadedStudy withSchema = parse(study);
  const LoadedStudy without = parse(paperDisturbed());
  expectSameStudy(withSchema.study, without.study);
  EXPECT_EQ(withSchema.resolved, without.resolved);
  EXPECT_FALSE(withSchema.resolved.contains("$schema"));
  study.insert("$schema", 3);
  EXPECT_EQ(errorOf(study), "$schema: expected a string (the URI of a JSON Schema), got 3");
  // Only at the top level.
  EXPECT_EQ(errorOf(with(paperDisturbed(), "plant.$schema", json(R"("x")"))),
            "plant.$schema: unknown key (expected one of A, B, C, numerator, denominator, G, x0)");
}

TEST(BadStudyFile, TopLevelNotAnObject) {
  EXPECT_EQ(errorOf("[1, 2]"), "test.json: expected a JSON object at the top level, got an array");
}

TEST(BadStudyFile, UnknownStudyName) {
  EXPECT_EQ(loadErrorOf("no-such-study"),
            "study: no built-in study or file named 'no-such-study' (built-in studies: generalization, "
            "generalization-n40, noise-sweep, paper, paper-disturbed, paper-monte-carlo, paper-nominal, paper-sweep, "
            "template-transfer-function)");
}

TEST(BadStudyFile, AliasIsNotOneStudy) {
  EXPECT_EQ(loadErrorOf("paper"),
            "study: 'paper' names several built-in studies (paper-nominal, paper-disturbed, "
            "paper-monte-carlo); load them one at a time");
}

TEST(BadStudyFile, UnreadableFile) {
  const QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  EXPECT_EQ(loadErrorOf(dir.path()),
            dir.path().toStdString() + ": cannot read the file: file to open is a directory");
}

TEST(StudyFile, LoadsAFileByPath) {
  const QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = QDir(dir.path()).filePath("study.json");
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  const QByteArray text = QJsonDocument(minimalStudy()).toJson();
  ASSERT_EQ(file.write(text), text.size());
  file.close();
  const LoadedStudy loaded = loadStudy(path);
  EXPECT_EQ(loaded.source, path);
  EXPECT_EQ(loaded.study.name, "minimal");
  file.remove();
  EXPECT_EQ(loadErrorOf(path).rfind("study: no built-in study or file named '" +
                                    path.toStdString() + "'", 0),
            0u);
}

TEST(StudyFile, TheReportMemberIsResolvedWithItsDefaultsAndParsesBack) {
  const QJsonObject document = with(minimalStudy(), "report",
                                    json(R"({"claim": {"kind": "max-error", "bound": 0.01, "text": "small"}, "note": "n"})"));
  const LoadedStudy loaded = parse(document);
  const QJsonObject expected{{"claim", QJsonObject{{"kind", "max-error"}, {"bound", 0.01}, {"text", "small"}, {"heading", "claim"}}},
                             {"note", "n"}};
  EXPECT_EQ(loaded.report, expected);
  EXPECT_EQ(loaded.resolved["report"].toObject(), expected);
  EXPECT_EQ(parse(loaded.resolved).report, expected) << "the resolved study parses to the same member";
  // Without the member, the resolved study has none.
  EXPECT_FALSE(parse(minimalStudy()).resolved.contains("report"));
  EXPECT_TRUE(parse(minimalStudy()).report.isEmpty());
  // The built-in paper studies carry the paper's captions and claims.
  EXPECT_EQ(parse(paperDisturbed()).report["captions"].toObject()["tracking"].toString(), QStringLiteral("After the paper's Figure 1"));
}

}  // namespace
}  // namespace koopinv::app
