// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// What the study-file tests share: studies to start from (the built-in ones, a minimal one),
/// documents with one field replaced, the message a document is refused with, and comparisons
/// of parsed studies field by field.

#include <string>

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "app/study/builtin_studies.h"
#include "app/study/study_file.h"

namespace koopinv::app::testing {

inline QJsonObject builtinJson(const QString& name) {
  return QJsonDocument::fromJson(builtinStudyText(name).value()).object();
}

inline QJsonObject paperDisturbed() { return builtinJson("paper-disturbed"); }

/// A JSON value from its text ("[1,2]", "\"x\"", "{}").
inline QJsonValue json(const char* text) {
  return QJsonDocument::fromJson("[" + QByteArray(text) + "]").array().at(0);
}

/// `document` with the value at the dotted `path` replaced (removed when undefined).
inline QJsonObject with(QJsonObject document, const QString& path, const QJsonValue& value) {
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

inline LoadedStudy parse(const QJsonObject& document) {
  return parseStudy(QJsonDocument(document).toJson(), "test.json");
}

/// The message parsing `document` fails with, or "no error".
inline std::string errorOf(const QByteArray& text) {
  try {
    parseStudy(text, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

inline std::string errorOf(const QJsonObject& document) {
  return errorOf(QJsonDocument(document).toJson());
}

inline std::string loadErrorOf(const QString& nameOrPath) {
  try {
    loadStudy(nameOrPath);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

inline Eigen::MatrixXd paperA() {
  Eigen::MatrixXd A(4, 4);
  A << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -1, -4, -5.5, -3.5;
  return A;
}

inline const Eigen::VectorXd kLastUnit = Eigen::VectorXd::Unit(4, 3);
inline const Eigen::RowVectorXd kPaperC = (Eigen::RowVectorXd(4) << -2, 1, 1, 0).finished();

inline void expectSameDisturbance(const Disturbance& a, const Disturbance& b) {
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.hold, b.hold);
}

inline void expectSameReference(const Reference& a, const Reference& b) {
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

inline void expectSameCase(const CaseSpec& a, const CaseSpec& b) {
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

inline void expectSameStudy(const Study& a, const Study& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.seeds, b.seeds);
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t i = 0; i < a.cases.size(); ++i) expectSameCase(a.cases[i], b.cases[i]);
}

/// The paper's study written with as few fields as the format allows, in transfer-function
/// form, with cases that change fields some defaults derive from.
inline QJsonObject minimalStudy() {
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

}  // namespace koopinv::app::testing
