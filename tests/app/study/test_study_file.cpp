// SPDX-License-Identifier: GPL-3.0-or-later
// Study files: the built-in studies, defaults, case merging, the resolved document, and every
// row of the table of bad inputs in docs/study-files.md with its exact message.

#include <string>

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"

namespace koopinv::app {
namespace {

QJsonObject builtinJson(const QString& name) {
  return QJsonDocument::fromJson(builtinStudyText(name).value()).object();
}

QJsonObject paperDisturbed() { return builtinJson("paper-disturbed"); }

/// A JSON value from its text ("[1,2]", "\"x\"", "{}").
QJsonValue json(const char* text) {
  return QJsonDocument::fromJson("[" + QByteArray(text) + "]").array().at(0);
}

/// `document` with the value at the dotted `path` replaced (removed when undefined).
QJsonObject with(QJsonObject document, const QString& path, const QJsonValue& value) {
  const qsizetype dot = path.indexOf('.');
  if (dot < 0) {
    if (value.isUndefined())
      document.remove(path);
    else
      document.insert(path, value);
    return document;
  }
  const QString head = path.left(dot);
  document.insert(head, with(document.value(head).toObject(), path.mid(dot + 1), value));
  return document;
}

LoadedStudy parse(const QJsonObject& document) {
  return parseStudy(QJsonDocument(document).toJson(), "test.json");
}

/// The message parsing `document` fails with, or "no error".
std::string errorOf(const QByteArray& text) {
  try {
    parseStudy(text, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string errorOf(const QJsonObject& document) {
  return errorOf(QJsonDocument(document).toJson());
}

std::string loadErrorOf(const QString& nameOrPath) {
  try {
    loadStudy(nameOrPath);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

Eigen::MatrixXd paperA() {
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -1, -4, -5.5, -3.5;
  return A;
}

const Eigen::VectorXd kLastUnit = Eigen::VectorXd::Unit(4, 3);
const Eigen::RowVectorXd kPaperC = (Eigen::RowVectorXd(4) << -2, 1, 1, 0).finished();

void expectSameDisturbance(const Disturbance& a, const Disturbance& b) {
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.hold, b.hold);
}

void expectSameReference(const Reference& a, const Reference& b) {
  EXPECT_EQ(a.kind, b.kind);
  ASSERT_EQ(a.components.size(), b.components.size());
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    EXPECT_EQ(a.components[i].amplitude, b.components[i].amplitude);
    EXPECT_EQ(a.components[i].frequency, b.components[i].frequency);
    EXPECT_EQ(a.components[i].phase, b.components[i].phase);
  }
  EXPECT_EQ(a.from, b.from);
  EXPECT_EQ(a.to, b.to);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.end, b.end);
  EXPECT_EQ(a.smoothness, b.smoothness);
  EXPECT_EQ(a.bandMin, b.bandMin);
  EXPECT_EQ(a.bandMax, b.bandMax);
  EXPECT_EQ(a.tones, b.tones);
  EXPECT_EQ(a.amplitude, b.amplitude);
}

void expectSameCase(const CaseSpec& a, const CaseSpec& b) {
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.method, b.method);
  expectSameReference(trainingReference(a), trainingReference(b));
  EXPECT_EQ(a.identification.design, b.identification.design);
  EXPECT_EQ(a.identification.settle, b.identification.settle);
  EXPECT_EQ(a.identification.derivatives, b.identification.derivatives);
  EXPECT_EQ(a.identification.regularisation.ridge, b.identification.regularisation.ridge);
  EXPECT_EQ(a.identification.regularisation.choice, b.identification.regularisation.choice);
  EXPECT_EQ(a.identification.regularisation.lambda, b.identification.regularisation.lambda);
  EXPECT_EQ(a.identification.regularisation.holdoutEvery, b.identification.regularisation.holdoutEvery);
  const std::vector<TestReference> ta = testReferences(a), tb = testReferences(b);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t q = 0; q < ta.size(); ++q) {
    EXPECT_EQ(ta[q].label, tb[q].label);
    expectSameReference(ta[q].reference, tb[q].reference);
    EXPECT_EQ(ta[q].windowBegin, tb[q].windowBegin);
    EXPECT_EQ(ta[q].windowEnd, tb[q].windowEnd);
  }
  EXPECT_EQ(a.plant.A, b.plant.A);
  EXPECT_EQ(a.plant.B, b.plant.B);
  EXPECT_EQ(a.plant.C, b.plant.C);
  EXPECT_EQ(a.plant.G, b.plant.G);
  EXPECT_EQ(a.plant.x0, b.plant.x0);
  EXPECT_EQ(a.relativeDegree, b.relativeDegree);
  expectSameReference(a.reference, b.reference);
  EXPECT_EQ(a.op.N, b.op.N);
  EXPECT_EQ(a.op.dt, b.op.dt);
  EXPECT_EQ(a.simulation.step, b.simulation.step);
  EXPECT_EQ(a.simulation.identifyWith, b.simulation.identifyWith);
  EXPECT_EQ(a.simulation.trackWith, b.simulation.trackWith);
  EXPECT_EQ(a.identification.samples.first, b.identification.samples.first);
  EXPECT_EQ(a.identification.samples.step, b.identification.samples.step);
  EXPECT_EQ(a.identification.samples.count, b.identification.samples.count);
  EXPECT_EQ(a.identification.repetitions, b.identification.repetitions);
  expectSameDisturbance(a.identification.disturbance, b.identification.disturbance);
  EXPECT_EQ(a.identification.rankThreshold, b.identification.rankThreshold);
  EXPECT_EQ(a.tracking.horizon, b.tracking.horizon);
  EXPECT_EQ(a.tracking.divergenceBound, b.tracking.divergenceBound);
  expectSameDisturbance(a.tracking.disturbance, b.tracking.disturbance);
  EXPECT_EQ(a.tracking.windowBegin, b.tracking.windowBegin);
  EXPECT_EQ(a.tracking.windowEnd, b.tracking.windowEnd);
}

void expectSameStudy(const Study& a, const Study& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.seeds, b.seeds);
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t i = 0; i < a.cases.size(); ++i) expectSameCase(a.cases[i], b.cases[i]);
}

/// The paper's study written with as few fields as the format allows, in transfer-function
/// form, with cases that change fields some defaults derive from.
QJsonObject minimalStudy() {
  return json(R"({
    "name": "minimal",
    "plant": {"numerator": [1, 1, -2], "denominator": [1, 3.5, 5.5, 4, 1]},
    "relative_degree": 2,
    "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.1},
    "operator": {"N": 5, "dt": 0.5},
    "identification": {"samples": {"first": 50.5, "step": 0.5, "count": 20}},
    "tracking": {"horizon": 100}
  })").toObject();
}

// ---- Built-in studies

TEST(BuiltinStudies, NamesAreSortedAndTheAliasExpands) {
  EXPECT_EQ(builtinStudyNames(),
            QStringList({"generalization", "generalization-n40", "noise-sweep", "paper-disturbed",
                         "paper-monte-carlo", "paper-nominal", "paper-sweep"}));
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

// ---- Bad input: one test per row of the table in docs/study-files.md

struct BadInput {
  const char* name;     ///< test name
  const char* path;     ///< dotted path in paper-disturbed to replace
  const char* value;    ///< JSON text of the new value; nullptr removes the field
  const char* message;  ///< the exact message
};

class BadStudy : public testing::TestWithParam<BadInput> {};

TEST_P(BadStudy, IsRejectedWithTheExactMessage) {
  const BadInput& row = GetParam();
  const QJsonValue value = row.value ? json(row.value) : QJsonValue(QJsonValue::Undefined);
  ASSERT_TRUE(row.value == nullptr || !value.isUndefined()) << "bad test JSON " << row.value;
  EXPECT_EQ(errorOf(with(paperDisturbed(), row.path, value)), row.message);
}

// clang-format off
const BadInput kBadInputs[] = {
  {"MissingName", "name", nullptr, "name: required field is missing (expected a non-empty string)"},
  {"EmptyName", "name", R"("")", R"(name: expected a non-empty string, got "")"},
  {"DescriptionNotString", "description", "3", "description: expected a string, got 3"},
  {"NegativeSeed", "seed", "-1", "seed: expected a non-negative integer, got -1"},
  {"FractionalSeed", "seed", "1.5", "seed: expected a non-negative integer, got 1.5"},
  {"UnknownTopLevelKey", "nme", R"("x")", "nme: unknown key (expected one of name, description, seed, seeds, method, plant, relative_degree, reference, operator, simulation, identification, tracking, cases, sweep, store_series, report)"},
  {"ReportNotObject", "report", "3", "report: expected an object, got 3"},
  {"UnknownReportKey", "report.caption", R"("x")", "report.caption: unknown key (expected one of captions, claim, note)"},
  {"UnknownCaptionedFigure", "report.captions.figure-1", R"("x")", "report.captions.figure-1: unknown key (expected one of tracking, error, monte-carlo)"},
  {"EmptyCaption", "report.captions.tracking", R"("")", R"(report.captions.tracking: expected a non-empty string, got "")"},
  {"UnknownClaimKind", "report.claim.kind", R"("bound")", R"(report.claim.kind: expected one of max-error, relative-bound, falls-with-repetitions, got "bound")"},
  {"ClaimWithoutBound", "report.claim.bound", nullptr, "report.claim.bound: required field is missing (expected a positive number)"},
  {"BoundOfFallingClaim", "report.claim", R"({"kind": "falls-with-repetitions", "text": "x", "bound": 1})", "report.claim.bound: applies to the kinds max-error and relative-bound, not falls-with-repetitions"},
  {"ClaimWithoutText", "report.claim.text", nullptr, "report.claim.text: required field is missing (expected a non-empty string)"},

  {"MissingPlant", "plant", nullptr, "plant: required field is missing (expected an object)"},
  {"PlantNotObject", "plant", "[1, 2]", "plant: expected an object, got [1,2]"},
  {"UnknownPlantKey", "plant.D", "0", "plant.D: unknown key (expected one of A, B, C, numerator, denominator, G, x0)"},
  {"BothPlantForms", "plant.numerator", "[1]", "plant: expected either A, B, C or numerator, denominator, got both forms"},
  {"NeitherPlantForm", "plant", R"({"x0": [0]})", R"(plant: expected A, B, C or numerator, denominator, got {"x0":[0]})"},
  {"EmptyA", "plant.A", "[]", "plant.A: expected a non-empty square array of arrays of numbers, got []"},
  {"ANotSquare", "plant.A", "[[0, 1], [0, 0, 1]]", "plant.A[1]: expected an array of 2 numbers, got [0,0,1]"},
  {"AEntryNotNumber", "plant.A", R"([[0, "1"], [0, 0]])", R"(plant.A[0][1]: expected a number, got "1")"},
  {"BWrongLength", "plant.B", "[0, 0, 1]", "plant.B: expected an array of 4 numbers, got [0,0,1]"},
  {"MissingC", "plant.C", nullptr, "plant.C: required field is missing (expected an array of 4 numbers)"},
  {"GInputWithStateSpace", "plant.G", R"("input")", R"(plant.G: expected an array of 4 numbers, got "input")"},
  {"X0WrongLength", "plant.x0", "[0]", "plant.x0: expected an array of 4 numbers, got [0]"},
  {"ZeroTransferFunction", "plant.C", "[0, 0, 0, 0]", "plant: the transfer function C (sI - A)^-1 B is zero"},
  {"UnstablePlant", "plant.A", "[[0,1,0,0],[0,0,1,0],[0,0,0,1],[2,2,-1,-2]]", "plant: expected all poles in the open left half plane (a stable plant), got a pole at 1"},
  {"TransferLeadingZero", "plant", R"({"numerator": [0, 1], "denominator": [1, 2, 1]})", "plant.numerator[0]: expected a non-zero leading coefficient, got 0"},
  {"TransferEmptyDenominator", "plant", R"({"numerator": [1], "denominator": []})", "plant.denominator: expected a non-empty array of numbers, got []"},
  {"TransferNotStrictlyProper", "plant", R"({"numerator": [1, 1, -2], "denominator": [1, 3, 2]})", "plant: expected a strictly proper transfer function (degree of numerator < degree of denominator), got degrees 2 and 2"},
  {"TransferBadG", "plant", R"({"numerator": [1, -1], "denominator": [1, 3, 2], "G": "output"})", R"(plant.G: expected "input" or an array of 2 numbers, got "output")"},

  {"MissingRelativeDegree", "relative_degree", nullptr, "relative_degree: required field is missing (expected a positive integer)"},
  {"ZeroRelativeDegree", "relative_degree", "0", "relative_degree: expected a positive integer, got 0"},
  {"WrongRelativeDegree", "relative_degree", "3", "relative_degree: expected 2 (the relative degree computed from the plant), got 3"},

  {"MissingReference", "reference", nullptr, "reference: required field is missing (expected an object)"},
  {"MissingReferenceKind", "reference.kind", nullptr, "reference.kind: required field is missing (expected one of sine, multisine, schroeder-multisine, smooth-step)"},
  {"UnknownReferenceKind", "reference.kind", R"("cosine")", R"(reference.kind: expected one of sine, multisine, schroeder-multisine, smooth-step, got "cosine")"},
  {"UnknownSineKey", "reference.components", "[]", "reference.components: unknown key (expected one of kind, amplitude, frequency, phase)"},
  {"MissingAmplitude", "reference.amplitude", nullptr, "reference.amplitude: required field is missing (expected a number)"},
  {"FrequencyNotNumber", "reference.frequency", R"("0.1")", R"(reference.frequency: expected a number, got "0.1")"},
  {"EmptyMultisine", "reference", R"({"kind": "multisine", "components": []})", "reference.components: expected a non-empty array of objects, got []"},
  {"MultisineComponentNotObject", "reference", R"({"kind": "multisine", "components": [1]})", "reference.components[0]: expected an object, got 1"},
  {"UnknownComponentKey", "reference", R"({"kind": "multisine", "components": [{"amplitude": 1, "frequency": 0.1}, {"amplitude": 1, "frequncy": 0.2}]})", "reference.components[1].frequncy: unknown key (expected one of amplitude, frequency, phase)"},
  {"SmoothStepEndBeforeStart", "reference", R"({"kind": "smooth-step", "from": 0, "to": 1, "start": 10, "end": 5})", "reference.end: expected a number greater than reference.start (10), got 5"},

  {"MissingOperator", "operator", nullptr, "operator: required field is missing (expected an object)"},
  {"MissingN", "operator.N", nullptr, "operator.N: required field is missing (expected a positive integer)"},
  {"ZeroN", "operator.N", "0", "operator.N: expected a positive integer, got 0"},
  {"FractionalN", "operator.N", "2.5", "operator.N: expected a positive integer, got 2.5"},
  {"NegativeDt", "operator.dt", "-0.5", "operator.dt: expected a positive number, got -0.5"},
  {"DtNotMultipleOfStep", "operator.dt", "0.505", "operator.dt: expected a whole multiple of simulation.step (0.01), got 0.505"},
  {"UnknownOperatorKey", "operator.T", "10", "operator.T: unknown key (expected one of N, dt)"},

  {"SimulationNotObject", "simulation", R"("foh")", R"(simulation: expected an object, got "foh")"},
  {"ZeroStep", "simulation.step", "0", "simulation.step: expected a positive number, got 0"},
  {"UnknownMethod", "simulation.identify_with", R"("rk4")", R"(simulation.identify_with: expected one of foh, zoh, partition, got "rk4")"},
  {"MethodNotString", "simulation.track_with", "1", "simulation.track_with: expected one of foh, zoh, partition, got 1"},

  {"MissingIdentification", "identification", nullptr, "identification: required field is missing (expected an object)"},
  {"MissingSamples", "identification.samples", nullptr, "identification.samples: required field is missing (expected an object)"},
  {"MissingCount", "identification.samples.count", nullptr, "identification.samples.count: required field is missing (expected a positive integer)"},
  {"NegativeCount", "identification.samples.count", "-3", "identification.samples.count: expected a positive integer, got -3"},
  {"FractionalCount", "identification.samples.count", "2.5", "identification.samples.count: expected a positive integer, got 2.5"},
  {"CountNotNumber", "identification.samples.count", R"("100")", R"(identification.samples.count: expected a positive integer, got "100")"},
  {"NegativeFirstSample", "identification.samples.first", "-1", "identification.samples.first: expected a non-negative number, got -1"},
  {"FirstSampleOffGrid", "identification.samples.first", "50.125", "identification.samples.first: expected a whole multiple of simulation.step (0.01), got 50.125"},
  {"ZeroSampleStep", "identification.samples.step", "0", "identification.samples.step: expected a positive number, got 0"},
  {"ZeroRepetitions", "identification.repetitions", "0", "identification.repetitions: expected a positive integer, got 0"},
  {"RankThresholdOne", "identification.rank_threshold", "1", "identification.rank_threshold: expected a number in (0, 1), got 1"},
  {"NegativeDisturbance", "identification.disturbance.w", "-0.1", "identification.disturbance.w: expected a non-negative number, got -0.1"},
  {"ZeroHold", "identification.disturbance.hold", "0", "identification.disturbance.hold: expected a positive number, got 0"},
  {"HoldOffGrid", "identification.disturbance.hold", "0.015625", "identification.disturbance.hold: expected a whole multiple of simulation.step (0.01), got 0.015625"},
  {"TrackingHoldOffGrid", "tracking.disturbance.hold", "0.015625", "tracking.disturbance.hold: expected a whole multiple of simulation.step (0.01), got 0.015625"},
  {"UnknownDisturbanceKey", "identification.disturbance.v", "0", "identification.disturbance.v: unknown key (expected one of w, h, hold)"},

  {"MissingTracking", "tracking", nullptr, "tracking: required field is missing (expected an object)"},
  {"MissingHorizon", "tracking.horizon", nullptr, "tracking.horizon: required field is missing (expected a positive number)"},
  {"UnknownTrackingKey", "tracking.horizn", "100", "tracking.horizn: unknown key (expected one of horizon, divergence_bound, disturbance, window, references)"},
  {"HorizonOffGrid", "tracking.horizon", "100.005", "tracking.horizon: expected a whole multiple of simulation.step (0.01), got 100.005"},
  {"ZeroDivergenceBound", "tracking.divergence_bound", "0", "tracking.divergence_bound: expected a positive number, got 0"},
  {"WindowWrongLength", "tracking.window", "[50]", "tracking.window: expected an array of 2 numbers, got [50]"},
  {"WindowReversed", "tracking.window", "[60, 50]", "tracking.window: expected [begin, end] with 0 <= begin < end <= horizon (100), got [60,50]"},
  {"WindowBeyondHorizon", "tracking.window", "[50, 120]", "tracking.window: expected [begin, end] with 0 <= begin < end <= horizon (100), got [50,120]"},
  {"WindowBetweenGridPoints", "tracking.window", "[50.50390625, 50.5078125]", "tracking.window: expected at least one grid point inside [50.50390625, 50.5078125], got none"},

  {"CasesNotArray", "cases", "{}", "cases: expected a non-empty array of objects, got {}"},
  {"NoCases", "cases", "[]", "cases: expected a non-empty array of objects, got []"},
  {"CaseNotObject", "cases", R"(["M=1"])", R"(cases[0]: expected an object, got "M=1")"},
  {"UnknownCaseKey", "cases", R"([{"label": "a", "seed": 2}])", "cases[0].seed: unknown key (expected one of label, method, plant, relative_degree, reference, operator, simulation, identification, tracking)"},
  {"MissingLabel", "cases", R"([{"operator": {"N": 10}}])", "cases[0].label: required field is missing (expected a non-empty string)"},
  {"DuplicateLabel", "cases", R"([{"label": "a"}, {"label": "b"}, {"label": "a"}])", R"(cases[2].label: expected a unique label (cases[0] has it too), got "a")"},
  {"CaseOverrideOutOfRange", "cases", R"([{"label": "M=1"}, {"label": "M=0", "identification": {"repetitions": 0}}])", "cases[1].identification.repetitions: expected a positive integer, got 0"},
  {"CaseOverrideUnknownKey", "cases", R"([{"label": "a", "tracking": {"horizn": 50}}])", "cases[0].tracking.horizn: unknown key (expected one of horizon, divergence_bound, disturbance, window, references)"},
  {"CaseOverrideWrongType", "cases", R"([{"label": "a", "tracking": 5}])", "cases[0].tracking: expected an object, got 5"},
  {"CaseOverrideOffGrid", "cases", R"([{"label": "a", "operator": {"dt": 0.505}}])", "cases[0].operator.dt: expected a whole multiple of simulation.step (0.01), got 0.505"},
  {"CaseOverridePlantCheck", "cases", R"([{"label": "a", "relative_degree": 1}])", "cases[0].relative_degree: expected 2 (the relative degree computed from the plant), got 1"},
  {"CaseBreaksStudyField", "cases", R"([{"label": "coarse", "simulation": {"step": 0.25}}])", "identification.disturbance.hold: expected a whole multiple of simulation.step (0.25), got 0.01 (in cases[0])"},

  {"UnknownCaseMethod", "method", R"("inverse")", R"(method: expected one of koopman, stable-inverse, causal-inverse, got "inverse")"},
  {"UnknownDesign", "identification.design", R"("shift")", R"(identification.design: expected one of per-basis, shifted, got "shift")"},
  {"ShiftedWithoutSettle", "identification.design", R"("shifted")", "identification.settle: required field is missing (expected the length in seconds of the plant's start transient, which the shifted design must skip (the method knows no model to compute it))"},
  {"NegativeSettle", "identification.settle", "-1", "identification.settle: expected a non-negative number, got -1"},
  {"ShiftedInsideTransient", "identification", R"({"samples": {"first": 50.5, "step": 0.5, "count": 100}, "repetitions": 1, "disturbance": {"w": 0.05, "h": 0.05, "hold": 0.01}, "rank_threshold": 1e-08, "design": "shifted", "settle": 45})", "identification.samples.first: the shifted design reads the long experiment from t = 40.5 (t_1 - N dt), inside the start transient (identification.settle = 45); expected t_1 >= 55, got 50.5"},
  {"UnknownDerivatives", "identification", R"({"samples": {"first": 50.5, "step": 0.5, "count": 100}, "repetitions": 1, "disturbance": {"w": 0.05, "h": 0.05, "hold": 0.01}, "rank_threshold": 1e-08, "design": "shifted", "settle": 30, "derivatives": "spline"})", R"(identification.derivatives: expected one of experiments, finite-difference, got "spline")"},
  {"UnknownRegularisation", "identification.regularisation", R"({"kind": "lasso"})", R"(identification.regularisation.kind: expected one of none, ridge, got "lasso")"},
  {"MissingLambda", "identification.regularisation", R"({"kind": "ridge"})", R"(identification.regularisation.lambda: required field is missing (expected a positive number (relative to s_1^2), "gcv" or "holdout"))"},
  {"UnknownLambdaRule", "identification.regularisation", R"({"kind": "ridge", "lambda": "aic"})", R"(identification.regularisation.lambda: expected a positive number (relative to s_1^2), "gcv" or "holdout", got "aic")"},
  {"NegativeLambda", "identification.regularisation", R"({"kind": "ridge", "lambda": -1})", R"(identification.regularisation.lambda: expected a positive number (relative to s_1^2), "gcv" or "holdout", got -1)"},
  {"HoldoutEveryWithGcv", "identification.regularisation", R"({"kind": "ridge", "lambda": "gcv", "holdout_every": 3})", R"(identification.regularisation.holdout_every: applies to "lambda": "holdout" only, got lambda "gcv")"},
  {"HoldoutEveryOne", "identification.regularisation", R"({"kind": "ridge", "lambda": "holdout", "holdout_every": 1})", "identification.regularisation.holdout_every: expected an integer >= 2 (every k-th sample is held out), got 1"},
  {"RidgeKeyWithNone", "identification.regularisation", R"({"kind": "none", "lambda": 0.1})", "identification.regularisation.lambda: unknown key (expected one of kind)"},
  {"SchroederBandReversed", "identification.reference", R"({"kind": "schroeder-multisine", "band": [6, 0.02], "tones": 10, "amplitude": 0.1})", "identification.reference.band: expected [w_min, w_max] with 0 <= w_min < w_max (rad/s), got [6,0.02]"},
  {"SchroederNoTones", "identification.reference", R"({"kind": "schroeder-multisine", "band": [0.02, 6], "tones": 0, "amplitude": 0.1})", "identification.reference.tones: expected a positive integer, got 0"},
  {"SchroederZeroAmplitude", "identification.reference", R"({"kind": "schroeder-multisine", "band": [0.02, 6], "tones": 10, "amplitude": 0})", "identification.reference.amplitude: expected a positive number, got 0"},
  {"NoTestReferences", "tracking.references", "[]", R"(tracking.references: expected a non-empty array of {"label", "reference", "window"}, got [])"},
  {"TestReferenceWithoutLabel", "tracking.references", R"([{"reference": {"kind": "sine", "amplitude": 1, "frequency": 0.2}}])", "tracking.references[0].label: required field is missing (expected a non-empty string)"},
  {"DuplicateTestReference", "tracking.references", R"([{"label": "a", "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.2}}, {"label": "a", "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.3}}])", R"(tracking.references[1].label: expected a unique label (references[0] has it too), got "a")"},
  {"TestWindowBeyondHorizon", "tracking.references", R"([{"label": "a", "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.2}, "window": [50, 120]}])", "tracking.references[0].window: expected [begin, end] with 0 <= begin < end <= horizon (100), got [50,120]"},
  {"TestReferenceBadKind", "tracking.references", R"([{"label": "a", "reference": {"kind": "ramp"}}])", R"(tracking.references[0].reference.kind: expected one of sine, multisine, schroeder-multisine, smooth-step, got "ramp")"},
  {"DuplicateEntryLabel", "cases", R"([{"label": "x", "tracking": {"references": [{"label": "y", "reference": {"kind": "sine", "amplitude": 1, "frequency": 0.2}}]}}, {"label": "x / y"}])", R"(cases: expected every entry label "<case> / <reference>" to be unique, got "x / y" twice)"},
  {"SeedAndSeeds", "seeds", "[1, 2]", "seeds: expected either seed or seeds, got both"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(StudyFile, BadStudy, testing::ValuesIn(kBadInputs),
                         [](const testing::TestParamInfo<BadInput>& info) {
                           return std::string(info.param.name);
                         });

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
            "test.json: not valid JSON at offset 14: object is missing after a comma");
  EXPECT_EQ(errorOf(""), "test.json: not valid JSON at offset 0: illegal value");
  EXPECT_EQ(errorOf(R"({"seed": 1e999})"),
            "test.json: not valid JSON at offset 14: illegal number");
}

TEST(BadStudyFile, TopLevelNotAnObject) {
  EXPECT_EQ(errorOf("[1, 2]"), "test.json: expected a JSON object at the top level, got an array");
}

TEST(BadStudyFile, UnknownStudyName) {
  EXPECT_EQ(loadErrorOf("no-such-study"),
            "study: no built-in study or file named 'no-such-study' (built-in studies: generalization, "
            "generalization-n40, noise-sweep, paper, paper-disturbed, paper-monte-carlo, paper-nominal, paper-sweep)");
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

}  // namespace
}  // namespace koopinv::app
