// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input: one test per row of the table in docs/study-files.md, with its exact message.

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

struct BadInput {
  const char* name;     ///< test name
  const char* path;     ///< dotted path in paper-disturbed to replace
  const char* value;    ///< JSON text of the new value; nullptr removes the field
  const char* message;  ///< the exact message
};

class BadStudy : public ::testing::TestWithParam<BadInput> {};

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
  {"UnknownTopLevelKey", "nme", R"("x")", "nme: unknown key; did you mean \"name\"? (expected one of name, description, seed, seeds, method, plant, relative_degree, reference, operator, simulation, identification, tracking, cases, sweep, store_series, report)"},
  {"ReportNotObject", "report", "3", "report: expected an object, got 3"},
  {"SchemaNotString", "$schema", "3", "$schema: expected a string (the URI of a JSON Schema), got 3"},
  {"MisspelledKeyGetsASuggestion", "identification.sample", "{}", "identification.sample: unknown key; did you mean \"samples\"? (expected one of reference, design, settle, derivatives, samples, repetitions, disturbance, rank_threshold, regularisation)"},
  {"KeyWithADashGetsTheUnderscoreOne", "simulation.identify-with", R"("zoh")", "simulation.identify-with: unknown key; did you mean \"identify_with\"? (expected one of step, identify_with, track_with)"},
  {"UnknownReportKey", "report.caption", R"("x")", "report.caption: unknown key; did you mean \"captions\"? (expected one of captions, claim, note)"},
  {"UnknownCaptionedFigure", "report.captions.figure-1", R"("x")", "report.captions.figure-1: unknown key (expected one of tracking, error, monte-carlo)"},
  {"EmptyCaption", "report.captions.tracking", R"("")", R"(report.captions.tracking: expected a non-empty string, got "")"},
  {"UnknownClaimKind", "report.claim.kind", R"("bound")", R"(report.claim.kind: expected one of max-error, relative-bound, falls-with-repetitions, got "bound")"},
  {"ClaimWithoutBound", "report.claim.bound", nullptr, "report.claim.bound: required field is missing (expected a positive number)"},
  {"BoundOfFallingClaim", "report.claim", R"({"kind": "falls-with-repetitions", "text": "x", "bound": 1})", "report.claim.bound: applies to the kinds max-error and relative-bound, not falls-with-repetitions"},
  {"ClaimWithoutText", "report.claim.text", nullptr, "report.claim.text: required field is missing (expected a non-empty string)"},
  {"CaptionsNotObject", "report.captions", R"("x")", R"(report.captions: expected an object, got "x")"},
  {"CaptionNotString", "report.captions.error", "3", "report.captions.error: expected a non-empty string, got 3"},
  {"ClaimNotObject", "report.claim", "3", "report.claim: expected an object, got 3"},
  {"ZeroBound", "report.claim.bound", "0", "report.claim.bound: expected a positive number, got 0"},
  {"EmptyHeading", "report.claim.heading", R"("")", R"(report.claim.heading: expected a non-empty string, got "")"},
  {"EmptyNote", "report.note", R"("")", R"(report.note: expected a non-empty string, got "")"},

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
  {"UnknownComponentKey", "reference", R"({"kind": "multisine", "components": [{"amplitude": 1, "frequency": 0.1}, {"amplitude": 1, "frequncy": 0.2}]})", "reference.components[1].frequncy: unknown key; did you mean \"frequency\"? (expected one of amplitude, frequency, phase)"},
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
  {"UnknownTrackingKey", "tracking.horizn", "100", "tracking.horizn: unknown key; did you mean \"horizon\"? (expected one of horizon, divergence_bound, disturbance, window, references)"},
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
  {"CaseOverrideUnknownKey", "cases", R"([{"label": "a", "tracking": {"horizn": 50}}])", "cases[0].tracking.horizn: unknown key; did you mean \"horizon\"? (expected one of horizon, divergence_bound, disturbance, window, references)"},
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

INSTANTIATE_TEST_SUITE_P(StudyFile, BadStudy, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace koopinv::app
