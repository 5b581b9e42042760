// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/study_writer.h"

#include <QJsonArray>

namespace koopinv::app::studyfile {

QJsonArray rows(const Eigen::MatrixXd& A) {
  QJsonArray json;
  for (Eigen::Index i = 0; i < A.rows(); ++i) json.append(numbers(A.row(i)));
  return json;
}

QJsonObject toJson(const SineComponent& c) {
  return {{"amplitude", c.amplitude}, {"frequency", c.frequency}, {"phase", c.phase}};
}

QJsonObject toJson(const Reference& reference) {
  QJsonObject json{{"kind", QString::fromStdString(referenceKindName(reference.kind))}};
  switch (reference.kind) {
    case ReferenceKind::sine:
      json = toJson(reference.components.front());
      json.insert("kind", QString::fromStdString(referenceKindName(reference.kind)));
      break;
    case ReferenceKind::multisine: {
      QJsonArray components;
      for (const SineComponent& c : reference.components) components.append(toJson(c));
      json.insert("components", components);
      break;
    }
    case ReferenceKind::schroeder_multisine:
      json.insert("band", QJsonArray{reference.bandMin, reference.bandMax});
      json.insert("tones", reference.tones);
      json.insert("amplitude", reference.amplitude);
      break;
    case ReferenceKind::smooth_step:
      json.insert("from", reference.from);
      json.insert("to", reference.to);
      json.insert("start", reference.start);
      json.insert("end", reference.end);
      break;
  }
  return json;
}

QJsonObject toJson(const Disturbance& d) { return {{"w", d.w}, {"h", d.h}, {"hold", d.hold}}; }

QJsonObject toJson(const SimulationSpec& s) {
  return {{"step", s.step},
          {"identify_with", holdName(s.identifyWith)},
          {"track_with", holdName(s.trackWith)}};
}

QJsonObject toJson(const RegularisationSpec& r) {
  if (!r.ridge) return {{"kind", "none"}};
  QJsonObject json{{"kind", "ridge"}};
  switch (r.choice) {
    case LambdaChoice::fixed: json.insert("lambda", r.lambda); break;
    case LambdaChoice::gcv: json.insert("lambda", "gcv"); break;
    case LambdaChoice::holdout:
      json.insert("lambda", "holdout");
      json.insert("holdout_every", r.holdoutEvery);
      break;
  }
  return json;
}

QJsonObject toJson(const IdentificationSpec& id, const Reference& reference) {
  const QJsonObject samples{{"first", id.samples.first},
                            {"step", id.samples.step},
                            {"count", id.samples.count}};
  QJsonObject json{{"reference", toJson(id.reference ? *id.reference : reference)},
                   {"design", designName(id.design)},
                   {"samples", samples},
                   {"repetitions", id.repetitions},
                   {"disturbance", toJson(id.disturbance)},
                   {"rank_threshold", id.rankThreshold},
                   {"regularisation", toJson(id.regularisation)}};
  if (id.design == Design::shifted) {
    json.insert("settle", id.settle);
    json.insert("derivatives", derivativeSourceName(id.derivatives));
  }
  return json;
}

QJsonObject toJson(const TrackingSpec& t) {
  QJsonObject json{{"horizon", t.horizon},
                   {"divergence_bound", t.divergenceBound},
                   {"disturbance", toJson(t.disturbance)},
                   {"window", QJsonArray{t.windowBegin, t.windowEnd}}};
  if (!t.references.empty()) {
    QJsonArray references;
    for (const TestReference& test : t.references)
      references.append(QJsonObject{{"label", QString::fromStdString(test.label)},
                                    {"reference", toJson(test.reference)},
                                    {"window", QJsonArray{test.windowBegin, test.windowEnd}}});
    json.insert("references", references);
  }
  return json;
}

}  // namespace koopinv::app::studyfile
