// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/study_file.h"

#include "common/json_text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <optional>
#include <stdexcept>

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>
#include <QJsonValue>
#include <QRegularExpression>

#include "app/study/builtin_studies.h"
#include "common/files.h"

namespace koopinv::app {

namespace {

const QStringList kCaseKeys = {"method",    "plant",      "relative_degree", "reference",
                               "operator",  "simulation", "identification",  "tracking"};
const QStringList kStudyKeys = QStringList{"name", "description", "seed", "seeds"} + kCaseKeys +
                               QStringList{"cases", "sweep", "store_series"};
/// Sweeps larger than this are refused: they are almost certainly a mistake.
constexpr qsizetype kMostSweepPoints = 100000;
/// Cases that keep their series when a sweep study does not say (store_series).
constexpr qsizetype kDefaultStoredSweepPoints = 5;
/// The label of the one case of a study without "cases".
const QString kDefaultLabel = QStringLiteral("default");

// ---- Reading JSON values at a path

/// A JSON value and the path it was read from; `value` is undefined for a missing field.
struct Node {
  QJsonValue value;
  QString path;

  bool missing() const { return value.isUndefined(); }
  Node field(const QString& key) const {
    return {value.toObject().value(key), path.isEmpty() ? key : path + '.' + key};
  }
  Node element(qsizetype i) const {
    return {value.toArray().at(i), path + '[' + QString::number(i) + ']'};
  }
};

/// The value as compact JSON, shortened when long.
QString compact(const QJsonValue& value) {
  QString inner = compactJson(value);
  constexpr qsizetype kLongest = 60;
  if (inner.size() > kLongest) inner = inner.left(kLongest - 3) + QStringLiteral("...");
  return inner;
}

[[noreturn]] void reject(const Node& node, const QString& expected) {
  if (node.missing())
    throw InputError(node.path, "required field is missing (expected " + expected + ")");
  throw InputError(node.path, "expected " + expected + ", got " + compact(node.value));
}

/// The object at `node`, whose keys must be among `keys`.
QJsonObject object(const Node& node, const QStringList& keys) {
  if (!node.value.isObject()) reject(node, QStringLiteral("an object"));
  const QJsonObject json = node.value.toObject();
  for (const QString& key : json.keys())
    if (!keys.contains(key))
      throw InputError(node.field(key).path,
                       "unknown key (expected one of " + keys.join(QStringLiteral(", ")) + ")");
  return json;
}

enum class Range { any, positive, nonNegative, unitInterval };

QString expectedNumber(Range range) {
  switch (range) {
    case Range::any: return QStringLiteral("a number");
    case Range::positive: return QStringLiteral("a positive number");
    case Range::nonNegative: return QStringLiteral("a non-negative number");
    case Range::unitInterval: return QStringLiteral("a number in (0, 1)");
  }
  return {};
}

bool inRange(double x, Range range) {
  switch (range) {
    case Range::any: return true;
    case Range::positive: return x > 0.0;
    case Range::nonNegative: return x >= 0.0;
    case Range::unitInterval: return x > 0.0 && x < 1.0;
  }
  return false;
}

double number(const Node& node, Range range = Range::any) {
  const double x = node.value.toDouble();
  if (!node.value.isDouble() || !std::isfinite(x) || !inRange(x, range))
    reject(node, expectedNumber(range));
  return x;
}

double number(const Node& node, Range range, double fallback) {
  return node.missing() ? fallback : number(node, range);
}

/// The value when it is a whole number representable as qint64.
std::optional<qint64> integral(const QJsonValue& value) {
  if (!value.isDouble()) return std::nullopt;
  const double x = value.toDouble();
  if (!(std::abs(x) < 0x1p63) || std::trunc(x) != x) return std::nullopt;
  return value.toInteger(static_cast<qint64>(x));
}

int positiveInteger(const Node& node) {
  const std::optional<qint64> n = integral(node.value);
  if (!n || *n < 1 || *n > std::numeric_limits<int>::max())
    reject(node, QStringLiteral("a positive integer"));
  return static_cast<int>(*n);
}

int positiveInteger(const Node& node, int fallback) {
  return node.missing() ? fallback : positiveInteger(node);
}

QString nonEmptyString(const Node& node) {
  if (!node.value.isString() || node.value.toString().isEmpty())
    reject(node, QStringLiteral("a non-empty string"));
  return node.value.toString();
}

/// The index of the string at `node` in `names`.
qsizetype choice(const Node& node, const QStringList& names) {
  const qsizetype i = names.indexOf(node.value.toString());
  if (!node.value.isString() || i < 0) reject(node, "one of " + names.join(QStringLiteral(", ")));
  return i;
}

QString arrayOf(Eigen::Index size) { return QStringLiteral("an array of %1 numbers").arg(size); }

Eigen::VectorXd vector(const Node& node, Eigen::Index size, const QString& expected) {
  if (!node.value.isArray() || node.value.toArray().size() != size) reject(node, expected);
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) v(i) = number(node.element(i));
  return v;
}

Eigen::VectorXd vector(const Node& node, Eigen::Index size) {
  return vector(node, size, arrayOf(size));
}

/// An optional array: zeros when missing.
Eigen::VectorXd vectorOrZeros(const Node& node, Eigen::Index size, const QString& expected) {
  if (node.missing()) return Eigen::VectorXd::Zero(size);
  return vector(node, size, expected);
}

Eigen::MatrixXd squareMatrix(const Node& node) {
  if (!node.value.isArray() || node.value.toArray().isEmpty())
    reject(node, QStringLiteral("a non-empty square array of arrays of numbers"));
  const Eigen::Index n = node.value.toArray().size();
  Eigen::MatrixXd A(n, n);
  for (Eigen::Index i = 0; i < n; ++i) A.row(i) = vector(node.element(i), n).transpose();
  return A;
}

/// Polynomial coefficients, highest power first, with a non-zero leading coefficient.
std::vector<double> coefficients(const Node& node) {
  if (!node.value.isArray() || node.value.toArray().isEmpty())
    reject(node, QStringLiteral("a non-empty array of numbers"));
  std::vector<double> c;
  for (qsizetype i = 0; i < node.value.toArray().size(); ++i) c.push_back(number(node.element(i)));
  if (c.front() == 0.0) reject(node.element(0), QStringLiteral("a non-zero leading coefficient"));
  return c;
}

// ---- Writing the explicit form

template <typename Derived>
QJsonArray numbers(const Eigen::MatrixBase<Derived>& v) {
  QJsonArray json;
  for (Eigen::Index i = 0; i < v.size(); ++i) json.append(v(i));
  return json;
}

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

// ---- The sections of a case

struct PlantReading {
  Plant plant;
  QJsonObject json;  ///< explicit, in the form given
};

PlantReading readPlant(const Node& node) {
  const QJsonObject given =
      object(node, {"A", "B", "C", "numerator", "denominator", "G", "x0"});
  const bool stateSpace = given.contains("A") || given.contains("B") || given.contains("C");
  const bool transfer = given.contains("numerator") || given.contains("denominator");
  if (stateSpace && transfer)
    throw InputError(node.path, QStringLiteral("expected either A, B, C or numerator, "
                                               "denominator, got both forms"));
  if (!stateSpace && !transfer) reject(node, QStringLiteral("A, B, C or numerator, denominator"));

  PlantReading reading;
  Plant& plant = reading.plant;
  QJsonObject& json = reading.json;
  if (stateSpace) {
    plant.A = squareMatrix(node.field("A"));
    const Eigen::Index n = plant.order();
    plant.B = vector(node.field("B"), n);
    plant.C = vector(node.field("C"), n).transpose();
    plant.G = vectorOrZeros(node.field("G"), n, arrayOf(n));
    json = {{"A", rows(plant.A)}, {"B", numbers(plant.B)}, {"C", numbers(plant.C)},
            {"G", numbers(plant.G)}};
  } else {
    const Node numeratorNode = node.field("numerator");
    const Node denominatorNode = node.field("denominator");
    const std::vector<double> numerator = coefficients(numeratorNode);
    const std::vector<double> denominator = coefficients(denominatorNode);
    if (numerator.size() >= denominator.size())
      throw InputError(node.path,
                       QStringLiteral("expected a strictly proper transfer function (degree of "
                                      "numerator < degree of denominator), got degrees %1 and %2")
                           .arg(numerator.size() - 1)
                           .arg(denominator.size() - 1));
    try {
      plant = plantFromTransferFunction(numerator, denominator);
    } catch (const std::invalid_argument& e) {
      throw InputError(node.path, QString::fromUtf8(e.what()));
    }
    json = {{"numerator", numeratorNode.value}, {"denominator", denominatorNode.value}};
    const Node G = node.field("G");
    if (G.value == QJsonValue(QStringLiteral("input"))) {
      plant.G = plant.B;
      json.insert("G", G.value);
    } else {
      plant.G = vectorOrZeros(G, plant.order(), "\"input\" or " + arrayOf(plant.order()));
      json.insert("G", numbers(plant.G));
    }
  }
  plant.x0 = vectorOrZeros(node.field("x0"), plant.order(), arrayOf(plant.order()));
  json.insert("x0", numbers(plant.x0));
  return reading;
}

/// Assumptions 2-3. Errors about the plant itself name `plant`, a relative degree that does
/// not match names `relative_degree`. Returns the warnings.
std::vector<std::string> checkPlant(const Plant& plant, const Node& plantNode, int relativeDegree,
                                    const Node& relativeDegreeNode) {
  PlantProperties properties;
  try {
    properties = analysePlant(plant);
  } catch (const std::invalid_argument& e) {
    throw InputError(plantNode.path, QString::fromUtf8(e.what()));
  }
  const AssumptionCheck intrinsic = checkAssumptions(properties, properties.relativeDegree);
  if (!intrinsic.errors.empty())
    throw InputError(plantNode.path, QString::fromStdString(intrinsic.errors.front()));
  const AssumptionCheck check = checkAssumptions(properties, relativeDegree);
  if (!check.errors.empty())
    throw InputError(relativeDegreeNode.path, QString::fromStdString(check.errors.front()));
  return check.warnings;
}

SineComponent sineComponent(const Node& node) {
  return {number(node.field("amplitude")), number(node.field("frequency")),
          number(node.field("phase"), Range::any, 0.0)};
}

Reference readReference(const Node& node, int relativeDegree) {
  if (!node.value.isObject()) reject(node, QStringLiteral("an object"));
  const std::vector<ReferenceKind> kinds = {ReferenceKind::sine, ReferenceKind::multisine,
                                            ReferenceKind::schroeder_multisine,
                                            ReferenceKind::smooth_step};
  QStringList names;
  for (ReferenceKind kind : kinds) names.append(QString::fromStdString(referenceKindName(kind)));
  switch (kinds[choice(node.field("kind"), names)]) {
    case ReferenceKind::sine: {
      object(node, {"kind", "amplitude", "frequency", "phase"});
      const SineComponent c = sineComponent(node);
      return Reference::sine(c.amplitude, c.frequency, c.phase);
    }
    case ReferenceKind::multisine: {
      object(node, {"kind", "components"});
      const Node componentsNode = node.field("components");
      if (!componentsNode.value.isArray() || componentsNode.value.toArray().isEmpty())
        reject(componentsNode, QStringLiteral("a non-empty array of objects"));
      std::vector<SineComponent> components;
      for (qsizetype i = 0; i < componentsNode.value.toArray().size(); ++i) {
        const Node component = componentsNode.element(i);
        object(component, {"amplitude", "frequency", "phase"});
        components.push_back(sineComponent(component));
      }
      return Reference::multisine(std::move(components));
    }
    case ReferenceKind::schroeder_multisine: {
      object(node, {"kind", "band", "tones", "amplitude"});
      const Node bandNode = node.field("band");
      const Eigen::VectorXd band = vector(bandNode, 2, QStringLiteral("[w_min, w_max] in rad/s"));
      const int tones = positiveInteger(node.field("tones"));
      if (!(band(0) >= 0.0 && (band(1) > band(0) || (tones == 1 && band(1) == band(0)))))
        reject(bandNode, QStringLiteral("[w_min, w_max] with 0 <= w_min < w_max (rad/s)"));
      constexpr int kMostTones = 100000;
      if (tones > kMostTones)
        reject(node.field("tones"), QStringLiteral("at most %1 tones").arg(kMostTones));
      return Reference::schroederMultisine(band(0), band(1), tones,
                                           number(node.field("amplitude"), Range::positive));
    }
    case ReferenceKind::smooth_step: {
      object(node, {"kind", "from", "to", "start", "end"});
      const double from = number(node.field("from"));
      const double to = number(node.field("to"));
      const Node startNode = node.field("start");
      const double start = number(startNode);
      const Node endNode = node.field("end");
      const double end = number(endNode);
      if (end <= start)
        reject(endNode, "a number greater than " + startNode.path + " (" + compact(start) + ")");
      return Reference::smoothStep(from, to, start, end, relativeDegree);
    }
  }
  throw std::logic_error("unhandled reference kind");
}

OperatorSpec readOperator(const Node& node) {
  object(node, {"N", "dt"});
  return {positiveInteger(node.field("N")), number(node.field("dt"), Range::positive)};
}

Hold readHold(const Node& node, Hold fallback) {
  if (node.missing()) return fallback;
  const std::vector<Hold> holds = {Hold::foh, Hold::zoh, Hold::partition};
  QStringList names;
  for (Hold hold : holds) names.append(QString::fromUtf8(holdName(hold)));
  return holds[choice(node, names)];
}

SimulationSpec readSimulation(const Node& node) {
  const SimulationSpec defaults;
  if (node.missing()) return defaults;
  object(node, {"step", "identify_with", "track_with"});
  return {number(node.field("step"), Range::positive, defaults.step),
          readHold(node.field("identify_with"), defaults.identifyWith),
          readHold(node.field("track_with"), defaults.trackWith)};
}

Disturbance readDisturbance(const Node& node) {
  const Disturbance defaults;
  if (node.missing()) return defaults;
  object(node, {"w", "h", "hold"});
  return {number(node.field("w"), Range::nonNegative, defaults.w),
          number(node.field("h"), Range::nonNegative, defaults.h),
          number(node.field("hold"), Range::positive, defaults.hold)};
}

RegularisationSpec readRegularisation(const Node& node) {
  RegularisationSpec spec;
  if (node.missing()) return spec;
  if (!node.value.isObject()) reject(node, QStringLiteral("an object such as {\"kind\": \"ridge\", \"lambda\": \"gcv\"}"));
  const Node kindNode = node.field("kind");
  if (choice(kindNode, {QStringLiteral("none"), QStringLiteral("ridge")}) == 0) {
    object(node, {"kind"});
    return spec;
  }
  object(node, {"kind", "lambda", "holdout_every"});
  spec.ridge = true;
  const Node lambdaNode = node.field("lambda");
  const QString expected = QStringLiteral("a positive number (relative to s_1^2), \"gcv\" or \"holdout\"");
  if (lambdaNode.value.isString()) {
    const QString text = lambdaNode.value.toString();
    if (text == QStringLiteral("gcv")) spec.choice = LambdaChoice::gcv;
    else if (text == QStringLiteral("holdout")) spec.choice = LambdaChoice::holdout;
    else reject(lambdaNode, expected);
  } else {
    const double lambda = lambdaNode.value.toDouble();
    if (!lambdaNode.value.isDouble() || !std::isfinite(lambda) || !(lambda > 0.0)) reject(lambdaNode, expected);
    spec.lambda = lambda;
  }
  const Node everyNode = node.field("holdout_every");
  if (!everyNode.missing()) {
    if (spec.choice != LambdaChoice::holdout)
      throw InputError(everyNode.path, QStringLiteral("applies to \"lambda\": \"holdout\" only, got lambda %1")
                                           .arg(compact(lambdaNode.value)));
    const int every = positiveInteger(everyNode);
    if (every < 2) reject(everyNode, QStringLiteral("an integer >= 2 (every k-th sample is held out)"));
    spec.holdoutEvery = every;
  }
  return spec;
}

IdentificationSpec readIdentification(const Node& node, int relativeDegree,
                                      std::vector<std::string>& warnings) {
  const IdentificationSpec defaults;
  object(node, {"reference", "design", "settle", "derivatives", "samples", "repetitions",
                "disturbance", "rank_threshold", "regularisation"});
  const Node samplesNode = node.field("samples");
  object(samplesNode, {"first", "step", "count"});
  IdentificationSpec id;
  const Node referenceNode = node.field("reference");
  if (!referenceNode.missing()) id.reference = readReference(referenceNode, relativeDegree);
  const Node designNode = node.field("design");
  if (!designNode.missing())
    id.design = choice(designNode, {QString::fromUtf8(designName(Design::per_basis)),
                                    QString::fromUtf8(designName(Design::shifted))}) == 0
                    ? Design::per_basis
                    : Design::shifted;
  const Node settleNode = node.field("settle");
  const Node derivativesNode = node.field("derivatives");
  if (id.design == Design::shifted) {
    if (settleNode.missing())
      reject(settleNode, QStringLiteral("the length in seconds of the plant's start transient, which the shifted "
                                        "design must skip (the method knows no model to compute it)"));
    id.settle = number(settleNode, Range::nonNegative);
    if (!derivativesNode.missing())
      id.derivatives = choice(derivativesNode, {QString::fromUtf8(derivativeSourceName(DerivativeSource::experiments)),
                                                QString::fromUtf8(derivativeSourceName(DerivativeSource::finite_difference))}) == 0
                           ? DerivativeSource::experiments
                           : DerivativeSource::finite_difference;
  } else {
    if (!settleNode.missing()) {
      number(settleNode, Range::nonNegative);
      warnings.push_back(settleNode.path.toStdString() + ": applies to the shifted design only; ignored with design per-basis");
    }
    if (!derivativesNode.missing())
      warnings.push_back(derivativesNode.path.toStdString() +
                         ": applies to the shifted design only; ignored with design per-basis");
  }
  id.samples = {number(samplesNode.field("first"), Range::nonNegative),
                number(samplesNode.field("step"), Range::positive),
                positiveInteger(samplesNode.field("count"))};
  id.repetitions = positiveInteger(node.field("repetitions"), defaults.repetitions);
  id.disturbance = readDisturbance(node.field("disturbance"));
  id.rankThreshold =
      number(node.field("rank_threshold"), Range::unitInterval, defaults.rankThreshold);
  id.regularisation = readRegularisation(node.field("regularisation"));
  if (id.regularisation.ridge && id.regularisation.choice == LambdaChoice::holdout) {
    const int held = id.samples.count / id.regularisation.holdoutEvery;
    if (held < 1 || id.samples.count - held < 2)
      throw InputError(node.field("regularisation").field("holdout_every").path,
                       QStringLiteral("expected a k that holds out at least one of the %1 samples and fits at least two, got %2")
                           .arg(id.samples.count)
                           .arg(id.regularisation.holdoutEvery));
  }
  if (id.design == Design::shifted && id.derivatives == DerivativeSource::finite_difference &&
      id.disturbance.active())
    warnings.push_back(derivativesNode.path.toStdString() +
                       ": finite differences of a noisy response amplify the noise by about step^-k in the k-th "
                       "derivative row; use \"experiments\" with a disturbance");
  return id;
}

/// The window [begin, end] at `node`, within the horizon.
std::pair<double, double> readWindow(const Node& node, double horizon) {
  const Eigen::VectorXd window = vector(node, 2);
  if (!(0.0 <= window(0) && window(0) < window(1) && window(1) <= horizon))
    reject(node, "[begin, end] with 0 <= begin < end <= horizon (" + compact(horizon) + ")");
  return {window(0), window(1)};
}

TrackingSpec readTracking(const Node& node, const SampleSpec& samples, int relativeDegree) {
  const TrackingSpec defaults;
  object(node, {"horizon", "divergence_bound", "disturbance", "window", "references"});
  TrackingSpec tracking;
  const Node horizonNode = node.field("horizon");
  tracking.horizon = number(horizonNode, Range::positive);
  tracking.divergenceBound =
      number(node.field("divergence_bound"), Range::positive, defaults.divergenceBound);
  tracking.disturbance = readDisturbance(node.field("disturbance"));
  const Node windowNode = node.field("window");
  if (windowNode.missing()) {
    if (samples.first >= tracking.horizon)
      reject(horizonNode, "a number greater than identification.samples.first (" +
                              compact(samples.first) + "), where the default window begins");
    tracking.windowBegin = samples.first;
    tracking.windowEnd = tracking.horizon;
  } else {
    std::tie(tracking.windowBegin, tracking.windowEnd) = readWindow(windowNode, tracking.horizon);
  }
  const Node referencesNode = node.field("references");
  if (!referencesNode.missing()) {
    if (!referencesNode.value.isArray() || referencesNode.value.toArray().isEmpty())
      reject(referencesNode, QStringLiteral("a non-empty array of {\"label\", \"reference\", \"window\"}"));
    QStringList labels;
    for (qsizetype q = 0; q < referencesNode.value.toArray().size(); ++q) {
      const Node entry = referencesNode.element(q);
      object(entry, {"label", "reference", "window"});
      TestReference test;
      const Node labelNode = entry.field("label");
      const QString label = nonEmptyString(labelNode);
      if (const qsizetype j = labels.indexOf(label); j >= 0)
        reject(labelNode, QStringLiteral("a unique label (references[%1] has it too)").arg(j));
      labels.append(label);
      test.label = label.toStdString();
      test.reference = readReference(entry.field("reference"), relativeDegree);
      const Node testWindow = entry.field("window");
      if (testWindow.missing()) {
        test.windowBegin = tracking.windowBegin;
        test.windowEnd = tracking.windowEnd;
      } else {
        std::tie(test.windowBegin, test.windowEnd) = readWindow(testWindow, tracking.horizon);
      }
      tracking.references.push_back(std::move(test));
    }
  }
  return tracking;
}

/// A grid problem "field: reason" from gridProblems as an input error on that field.
InputError gridError(const std::string& problem) {
  const QString text = QString::fromStdString(problem);
  const qsizetype colon = text.indexOf(QStringLiteral(": "));
  if (colon < 0) return InputError(QString(), text);
  return InputError(text.left(colon), text.mid(colon + 2));
}

struct CaseReading {
  CaseSpec spec;
  QJsonObject json;  ///< the case's fields, explicit
  std::vector<std::string> warnings;       ///< about the plant, without a path
  std::vector<std::string> fieldWarnings;  ///< "path: reason"
};

/// The case fields of `document` (a study, or a study with a case merged in).
CaseReading readCase(const QJsonObject& document, const QString& label) {
  const Node root{document, QString()};
  CaseReading reading;
  CaseSpec& spec = reading.spec;
  spec.label = label.toStdString();
  const Node methodNode = root.field("method");
  if (!methodNode.missing()) {
    const std::vector<Method> methods = {Method::koopman, Method::stable_inverse, Method::causal_inverse};
    QStringList names;
    for (const Method m : methods) names.append(QString::fromUtf8(methodName(m)));
    spec.method = methods[static_cast<std::size_t>(choice(methodNode, names))];
  }
  const Node plantNode = root.field("plant");
  const PlantReading plant = readPlant(plantNode);
  spec.plant = plant.plant;
  const Node relativeDegreeNode = root.field("relative_degree");
  spec.relativeDegree = positiveInteger(relativeDegreeNode);
  spec.reference = readReference(root.field("reference"), spec.relativeDegree);
  spec.op = readOperator(root.field("operator"));
  spec.simulation = readSimulation(root.field("simulation"));
  std::vector<std::string> identificationWarnings;
  spec.identification = readIdentification(root.field("identification"), spec.relativeDegree,
                                           identificationWarnings);
  spec.tracking = readTracking(root.field("tracking"), spec.identification.samples, spec.relativeDegree);

  reading.warnings = checkPlant(spec.plant, plantNode, spec.relativeDegree, relativeDegreeNode);
  if (spec.method == Method::koopman) {
    reading.fieldWarnings = identificationWarnings;
    const Reference& training = trainingReference(spec);
    // A training multisine that stops short of the Nyquist-like frequency pi/dt of the shifts
    // leaves O with singular values that decay into the noise: the fit then swings by orders
    // of magnitude with the rank threshold.
    const double reach = std::numbers::pi / spec.op.dt;
    if (training.kind == ReferenceKind::schroeder_multisine && training.bandMax < 0.9 * reach) {
      const QString field = root.field("identification").field("reference").missing()
                                ? QStringLiteral("reference.band")
                                : QStringLiteral("identification.reference.band");
      reading.fieldWarnings.push_back(
          QStringLiteral("%1: the training band ends at %2 rad/s, short of pi/dt = %3 rad/s; K then depends "
                         "strongly on identification.rank_threshold")
              .arg(field, compact(training.bandMax), QString::number(reach, 'g', 4))
              .toStdString());
    }
  }
  if (const std::vector<std::string> problems = gridProblems(spec); !problems.empty())
    throw gridError(problems.front());

  reading.json = {{"method", methodName(spec.method)},
                  {"plant", plant.json},
                  {"relative_degree", spec.relativeDegree},
                  {"reference", toJson(spec.reference)},
                  {"operator", QJsonObject{{"N", spec.op.N}, {"dt", spec.op.dt}}},
                  {"simulation", toJson(spec.simulation)},
                  {"identification", toJson(spec.identification, spec.reference)},
                  {"tracking", toJson(spec.tracking)}};
  return reading;
}

// ---- Cases

/// Whether `override` selects another variant of an object than `base` does: another
/// reference `kind`, or the other plant form (A, B, C against numerator, denominator).
bool switchesVariant(const QJsonObject& base, const QJsonObject& override) {
  const QString kind = QStringLiteral("kind");
  if (override.contains(kind) && override.value(kind) != base.value(kind)) return true;
  const auto form = [](const QJsonObject& o) {
    if (o.contains(QStringLiteral("A"))) return 1;
    if (o.contains(QStringLiteral("numerator")) || o.contains(QStringLiteral("denominator"))) return 2;
    return 0;
  };
  return form(override) != 0 && form(base) != 0 && form(override) != form(base);
}

/// `base` with `override` merged in: objects merge key by key, arrays and scalars replace, and
/// an object that switches variant (switchesVariant) replaces the study's whole object.
QJsonObject merged(QJsonObject base, const QJsonObject& override) {
  for (auto it = override.constBegin(); it != override.constEnd(); ++it) {
    const QJsonValue current = base.value(it.key());
    if (current.isObject() && it.value().isObject() &&
        !switchesVariant(current.toObject(), it.value().toObject()))
      base.insert(it.key(), merged(current.toObject(), it.value().toObject()));
    else
      base.insert(it.key(), it.value());
  }
  return base;
}

/// The fields of `a` that differ from `b`, recursively into objects.
QJsonObject difference(const QJsonObject& a, const QJsonObject& b) {
  QJsonObject result;
  for (auto it = a.constBegin(); it != a.constEnd(); ++it) {
    const QJsonValue other = b.value(it.key());
    if (it.value().isObject() && other.isObject()) {
      const QJsonObject inner = difference(it.value().toObject(), other.toObject());
      if (!inner.isEmpty()) result.insert(it.key(), inner);
    } else if (it.value() != other) {
      result.insert(it.key(), it.value());
    }
  }
  return result;
}

/// Whether the value at `path` of a merged case came from the case's `override`: the override
/// holds the path, or replaced a value that contains it. Only the path up to the first space
/// counts ("identification.samples (last sample time)").
bool fromOverride(const QJsonObject& override, const QString& path) {
  static const QRegularExpression step(QStringLiteral(R"([^.\[\]]+|\[\d+\])"));
  QJsonValue current = override;
  bool entered = false;
  for (auto it = step.globalMatch(path.section(' ', 0, 0)); it.hasNext();) {
    const QString token = it.next().captured();
    if (!current.isObject()) return true;
    if (token.startsWith('[')) return false;
    current = current.toObject().value(token);
    if (current.isUndefined()) return false;
    entered = true;
  }
  return entered;
}

void addUnique(std::vector<std::string>& list, const std::string& item) {
  if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
}

}  // namespace


// ---- Sweeps

/// One axis of a sweep: the case field (a dotted path) and its values.
struct SweepAxis {
  QString path;
  QJsonArray values;
};

/// The axes of "sweep": {"operator.N": [2, 4], "operator.dt": [0.25, 0.5]}.
std::vector<SweepAxis> sweepAxes(const Node& node) {
  std::vector<SweepAxis> axes;
  if (node.missing()) return axes;
  if (!node.value.isObject() || node.value.toObject().isEmpty())
    reject(node, QStringLiteral("an object of case fields and their values, e.g. {\"operator.N\": [10, 20]}"));
  qsizetype points = 1;
  const QJsonObject sweep = node.value.toObject();
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const Node axis{it.value(), QStringLiteral("sweep[\"%1\"]").arg(it.key())};
    const QString head = it.key().section(QLatin1Char('.'), 0, 0);
    if (!kCaseKeys.contains(head) || it.key().split(QLatin1Char('.')).contains(QString()))
      throw InputError(axis.path, QStringLiteral("expected a case field such as operator.N (one of %1, then its keys), got \"%2\"")
                                      .arg(kCaseKeys.join(QStringLiteral(", ")), it.key()));
    if (!it.value().isArray() || it.value().toArray().isEmpty())
      reject(axis, QStringLiteral("a non-empty array of values"));
    for (const QJsonValue& v : it.value().toArray())
      if (!v.isDouble() && !v.isString() && !v.isBool()) reject(axis, QStringLiteral("an array of numbers or strings"));
    points *= it.value().toArray().size();
    if (points > kMostSweepPoints)
      throw InputError(node.path, QStringLiteral("expected at most %1 points, got more").arg(kMostSweepPoints));
    axes.push_back({it.key(), it.value().toArray()});
  }
  return axes;
}

/// `object` with the value at the dotted `path` set.
QJsonObject withPath(QJsonObject object, const QStringList& path, const QJsonValue& value) {
  if (path.size() == 1) {
    object.insert(path.front(), value);
    return object;
  }
  object.insert(path.front(), withPath(object.value(path.front()).toObject(), path.mid(1), value));
  return object;
}

/// One point of a sweep: its override and its label ("N=20 dt=0.5").
struct SweepPoint {
  QJsonObject override;
  QString label;
};

std::vector<SweepPoint> sweepPoints(const std::vector<SweepAxis>& axes) {
  std::vector<SweepPoint> points{SweepPoint{}};
  for (const SweepAxis& axis : axes) {
    std::vector<SweepPoint> next;
    for (const SweepPoint& point : points) {
      for (const QJsonValue& value : axis.values) {
        const QString name = axis.path.section(QLatin1Char('.'), -1);
        const QString text = value.isString() ? value.toString() : compact(value);
        next.push_back({withPath(point.override, axis.path.split(QLatin1Char('.')), value),
                        point.label.isEmpty() ? name + '=' + text : point.label + ' ' + name + '=' + text});
      }
    }
    points = std::move(next);
  }
  return points;
}

/// Which cases keep their series: "all", "none", a list of labels, or by default all cases, or
/// for a sweep a handful spread over it (the first and last among them).
std::vector<bool> storedSeries(const Node& node, const QStringList& labels, bool swept) {
  const auto all = [&](bool keep) { return std::vector<bool>(static_cast<std::size_t>(labels.size()), keep); };
  if (node.missing()) {
    if (!swept || labels.size() <= kDefaultStoredSweepPoints) return all(true);
    std::vector<bool> keep = all(false);
    for (qsizetype i = 0; i < kDefaultStoredSweepPoints; ++i)
      keep[static_cast<std::size_t>(i * (labels.size() - 1) / (kDefaultStoredSweepPoints - 1))] = true;
    return keep;
  }
  if (node.value == QJsonValue(QStringLiteral("all"))) return all(true);
  if (node.value == QJsonValue(QStringLiteral("none"))) return all(false);
  if (!node.value.isArray()) reject(node, QStringLiteral("\"all\", \"none\" or an array of case labels"));
  std::vector<bool> keep = all(false);
  for (qsizetype i = 0; i < node.value.toArray().size(); ++i) {
    const Node entry = node.element(i);
    const qsizetype at = labels.indexOf(entry.value.toString());
    if (!entry.value.isString() || at < 0)
      reject(entry, QStringLiteral("the label of a case (such as \"%1\")").arg(labels.front()));
    keep[static_cast<std::size_t>(at)] = true;
  }
  return keep;
}

Reference parseReference(const QJsonValue& value, int relativeDegree, const QString& path) {
  return readReference(Node{value, path}, relativeDegree);
}

LoadedStudy parseStudy(const QByteArray& json, const QString& source) {
  QJsonParseError parseError;
  const QJsonDocument document = QJsonDocument::fromJson(json, &parseError);
  if (parseError.error != QJsonParseError::NoError)
    throw InputError(source, QStringLiteral("not valid JSON at offset %1: %2")
                                 .arg(parseError.offset)
                                 .arg(parseError.errorString()));
  if (!document.isObject())
    throw InputError(source,
                     QStringLiteral("expected a JSON object at the top level, got an array"));

  const QJsonObject top = document.object();
  const Node root{top, QString()};
  object(root, kStudyKeys);

  LoadedStudy loaded;
  loaded.source = source;
  Study& study = loaded.study;
  const QString name = nonEmptyString(root.field("name"));
  study.name = name.toStdString();
  const Node descriptionNode = root.field("description");
  if (!descriptionNode.missing() && !descriptionNode.value.isString())
    reject(descriptionNode, QStringLiteral("a string"));
  const QString description = descriptionNode.value.toString();
  study.description = description.toStdString();
  const Node seedNode = root.field("seed");
  if (!seedNode.missing()) {
    const std::optional<qint64> seed = integral(seedNode.value);
    if (!seed || *seed < 0) reject(seedNode, QStringLiteral("a non-negative integer"));
    study.seed = static_cast<std::uint64_t>(*seed);
  }
  const Node seedsNode = root.field("seeds");
  if (!seedsNode.missing()) {
    if (!seedNode.missing())
      throw InputError(seedsNode.path, QStringLiteral("expected either seed or seeds, got both"));
    if (!seedsNode.value.isArray() || seedsNode.value.toArray().isEmpty())
      reject(seedsNode, QStringLiteral("a non-empty array of distinct non-negative integers"));
    for (qsizetype i = 0; i < seedsNode.value.toArray().size(); ++i) {
      const Node entry = seedsNode.element(i);
      const std::optional<qint64> seed = integral(entry.value);
      if (!seed || *seed < 0) reject(entry, QStringLiteral("a non-negative integer"));
      const auto value = static_cast<std::uint64_t>(*seed);
      if (std::find(study.seeds.begin(), study.seeds.end(), value) != study.seeds.end())
        reject(entry, QStringLiteral("a seed not listed before"));
      study.seeds.push_back(value);
    }
    study.seed = study.seeds.front();
  }

  const CaseReading base = readCase(top, kDefaultLabel);

  Node casesNode = root.field("cases");
  if (casesNode.missing())
    casesNode.value = QJsonArray{QJsonObject{{"label", kDefaultLabel}}};
  else if (!casesNode.value.isArray() || casesNode.value.toArray().isEmpty())
    reject(casesNode, QStringLiteral("a non-empty array of objects"));

  const Node sweepNode = root.field("sweep");
  const std::vector<SweepPoint> points = sweepNode.missing() ? std::vector<SweepPoint>{SweepPoint{}}
                                                             : sweepPoints(sweepAxes(sweepNode));
  const bool swept = !sweepNode.missing();
  const bool namedCases = !root.field("cases").missing();

  QJsonArray resolvedCases;
  QStringList caseLabels;  // as written
  QStringList labels;      // of every case run, sweep points included
  for (qsizetype i = 0; i < casesNode.value.toArray().size(); ++i) {
    const Node entry = casesNode.element(i);
    QJsonObject written = object(entry, QStringList{"label"} + kCaseKeys);
    const Node labelNode = entry.field("label");
    const QString caseLabel = nonEmptyString(labelNode);
    if (const qsizetype j = caseLabels.indexOf(caseLabel); j >= 0)
      reject(labelNode, QStringLiteral("a unique label (cases[%1] has it too)").arg(j));
    caseLabels.append(caseLabel);
    written.remove("label");

    for (const SweepPoint& point : points) {
      // A sweep point overrides the case as the case overrides the study.
      const QJsonObject override = merged(written, point.override);
      const QString label = !swept ? caseLabel : namedCases ? caseLabel + ' ' + point.label : point.label;
      CaseReading reading;
      try {
        reading = readCase(merged(top, override), label);
      } catch (const InputError& e) {
        if (swept && fromOverride(point.override, e.path()))
          throw InputError(QStringLiteral("sweep[\"%1\"]").arg(e.path()), e.reason() + " (at the point " + point.label + ")");
        if (fromOverride(written, e.path()))
          throw InputError(entry.path + '.' + e.path(), e.reason() + (swept ? " (at the sweep point " + point.label + ")" : QString()));
        throw InputError(e.path(), e.reason() + " (in " + (swept ? "the sweep point " + point.label : entry.path) + ")");
      }
      const QString warningPath = override.contains("plant") ? entry.path + ".plant" : "plant";
      for (const std::string& warning : reading.warnings)
        addUnique(loaded.warnings, warningPath.toStdString() + ": " + warning);
      for (const std::string& warning : reading.fieldWarnings) {
        const QString path = QString::fromStdString(warning).section(QStringLiteral(": "), 0, 0);
        addUnique(loaded.warnings, (fromOverride(override, path) ? entry.path.toStdString() + "." : std::string()) + warning);
      }
      if (!swept) {
        QJsonObject resolvedCase = merged(written, difference(reading.json, base.json));
        resolvedCase.insert("label", caseLabel);
        resolvedCases.append(resolvedCase);
      }
      labels.append(label);
      study.cases.push_back(std::move(reading.spec));
    }
  }
  // Every entry (case, test reference) is stored under its label: they must differ.
  QStringList entries;
  for (const CaseSpec& spec : study.cases) {
    for (const TestReference& test : testReferences(spec)) {
      const QString entry = QString::fromStdString(entryLabel(spec, test));
      if (entries.contains(entry))
        throw InputError(QStringLiteral("cases"), QStringLiteral("expected every entry label \"<case> / <reference>\" to be unique, got \"%1\" twice")
                                                      .arg(entry));
      entries << entry;
    }
  }
  loaded.storeSeries = storedSeries(root.field("store_series"), labels, swept);

  if (swept) {
    // A sweep study is stored as written (with its seed): its hundreds of cases are derived
    // from it, and parsing it again gives the same cases.
    loaded.resolved = top;
    if (study.seeds.empty()) loaded.resolved.insert("seed", static_cast<qint64>(study.seed));
    return loaded;
  }
  loaded.resolved = base.json;
  loaded.resolved.insert("name", name);
  loaded.resolved.insert("description", description);
  if (study.seeds.empty()) {
    loaded.resolved.insert("seed", static_cast<qint64>(study.seed));
  } else {
    loaded.resolved.insert("seeds", root.field("seeds").value);
  }
  loaded.resolved.insert("cases", resolvedCases);
  if (!root.field("store_series").missing()) loaded.resolved.insert("store_series", root.field("store_series").value);
  return loaded;
}

LoadedStudy loadStudy(const QString& nameOrPath) {
  if (const std::optional<QByteArray> text = builtinStudyText(nameOrPath))
    return parseStudy(*text, QStringLiteral("built-in"));
  if (const QStringList studies = expandStudyName(nameOrPath); studies.size() > 1)
    throw InputError(QStringLiteral("study"),
                     QStringLiteral("'%1' names several built-in studies (%2); load them one "
                                    "at a time")
                         .arg(nameOrPath, studies.join(QStringLiteral(", "))));
  if (!QFileInfo::exists(nameOrPath)) {
    QStringList known = builtinStudyAliases() + builtinStudyNames();
    known.sort();
    throw InputError(QStringLiteral("study"),
                     QStringLiteral("no built-in study or file named '%1' (built-in studies: %2)")
                         .arg(nameOrPath, known.join(QStringLiteral(", "))));
  }
  return parseStudy(readWholeFile(nameOrPath), nameOrPath);
}

}  // namespace koopinv::app
