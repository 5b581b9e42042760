// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/study/case_reader.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "app/study/study_writer.h"

namespace koopinv::app::studyfile {

const QStringList& caseKeys() {
  static const QStringList keys = {"method",    "plant",      "relative_degree", "reference",
                                   "operator",  "simulation", "identification",  "tracking"};
  return keys;
}

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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


}  // namespace koopinv::app::studyfile
