// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/run/run_output.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include <QJsonArray>
#include <QStringList>

#include "common/json_text.h"
#include "core/number_text.h"

namespace koopinv::app {
namespace {

QJsonArray numbers(const Eigen::VectorXd& values) {
  QJsonArray array;
  for (Eigen::Index i = 0; i < values.size(); ++i) array.append(jsonNumber(values(i)));
  return array;
}

QString listText(const std::vector<std::complex<double>>& values) {
  QStringList parts;
  for (const auto& z : values) parts << QString::fromStdString(complexText(z));
  return parts.isEmpty() ? QStringLiteral("none") : parts.join(QStringLiteral(", "));
}

QString metricText(double value) {
  return std::isfinite(value) ? QString::number(value, 'g', 4) : QStringLiteral("n/a");
}

}  // namespace

QJsonObject caseJson(const CaseResult& result) {
  QJsonObject c;
  c[QStringLiteral("label")] = QString::fromStdString(result.label);
  c[QStringLiteral("case")] = QString::fromStdString(result.caseLabel);
  c[QStringLiteral("reference")] =
      result.reference.empty() ? QJsonValue() : QJsonValue(QString::fromStdString(result.reference));
  c[QStringLiteral("method")] = QString::fromUtf8(methodName(result.method));
  c[QStringLiteral("status")] =
      QString::fromUtf8(statusName(result.status));
  const bool identified = result.method == Method::koopman;
  c[QStringLiteral("design")] = identified ? QJsonValue(QString::fromUtf8(designName(result.design))) : QJsonValue();
  c[QStringLiteral("K")] = identified ? QJsonValue(numbers(result.fit.K)) : QJsonValue();
  c[QStringLiteral("rank")] = identified ? QJsonValue(result.fit.rank) : QJsonValue();
  c[QStringLiteral("threshold")] = identified ? QJsonValue(result.fit.threshold) : QJsonValue();
  c[QStringLiteral("singular_values")] = identified ? QJsonValue(numbers(result.fit.singularValues)) : QJsonValue();
  c[QStringLiteral("residual")] = identified ? jsonNumber(result.fit.residual) : QJsonValue();
  c[QStringLiteral("lambda")] = identified && result.fit.lambda > 0.0 ? QJsonValue(result.fit.lambda) : QJsonValue();
  c[QStringLiteral("experiments")] = result.experiments;
  c[QStringLiteral("diverged_at")] =
      result.tracking.diverged ? QJsonValue(result.tracking.divergedAt) : QJsonValue();
  QJsonArray warnings;
  for (const Warning& w : result.warnings)
    warnings.append(QJsonObject{{QStringLiteral("code"), QString::fromStdString(w.code)},
                                {QStringLiteral("message"), QString::fromStdString(w.message)}});
  c[QStringLiteral("warnings")] = warnings;
  if (result.tracking.metrics) {
    const TrackingMetrics& m = *result.tracking.metrics;
    QJsonObject metrics;
    for (const MetricField& field : kTrackingMetrics) metrics[QLatin1String(field.name)] = jsonNumber(m.*field.value);
    c[QStringLiteral("metrics")] = metrics;
  } else {
    c[QStringLiteral("metrics")] = QJsonValue();
  }
  return c;
}

QJsonObject runJson(const RunResult& run) {
  QJsonObject r;
  r[QStringLiteral("study")] = QString::fromStdString(run.study->study.name);
  r[QStringLiteral("seed")] = static_cast<qint64>(run.seed);
  r[QStringLiteral("status")] = QStringLiteral("ok");
  QJsonArray cases;
  for (const CaseResult& c : run.cases) cases.append(caseJson(c));
  r[QStringLiteral("cases")] = cases;
  return r;
}

int warningCount(const RunResult& run) {
  int count = 0;
  for (const CaseResult& c : run.cases) count += static_cast<int>(c.warnings.size());
  return count;
}

QString warningsText(const RunResult& run) {
  QString out;
  // A warning of the case's identification is in every entry of the case: said once, of the case.
  std::set<std::pair<std::string, std::string>> said;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    const CaseResult& c = run.cases[i];
    for (const Warning& w : c.warnings) {
      if (!said.insert({c.caseLabel, w.message}).second) continue;
      bool everyEntry = true, severalEntries = false;
      for (std::size_t j = 0; j < run.cases.size(); ++j) {
        if (j == i || run.caseOf[j] != run.caseOf[i]) continue;
        severalEntries = true;
        const auto& others = run.cases[j].warnings;
        if (std::none_of(others.begin(), others.end(), [&](const Warning& o) { return o.message == w.message; }))
          everyEntry = false;
      }
      const std::string& label = severalEntries && everyEntry ? c.caseLabel : c.label;
      out += QStringLiteral("koopinv: warning: %1 seed %2, %3: %4 [%5]\n")
                 .arg(QString::fromStdString(run.study->study.name))
                 .arg(run.seed)
                 .arg(QString::fromStdString(label), QString::fromStdString(w.message), QString::fromStdString(w.code));
    }
  }
  return out;
}

QString plantSummary(const PlantProperties& p) {
  std::vector<std::complex<double>> unstableZeros;
  for (const auto& z : p.zeros)
    if (z.real() > 0.0) unstableZeros.push_back(z);
  return QStringLiteral("order %1, relative degree %2; poles %3; zeros %4 (right half plane: %5); "
                        "high-frequency gain %6, DC gain %7")
      .arg(p.poles.size())
      .arg(p.relativeDegree)
      .arg(listText(p.poles), listText(p.zeros), listText(unstableZeros),
           QString::number(p.highFrequencyGain, 'g', 6), QString::number(p.dcGain, 'g', 6));
}

namespace {

/// Whether two plants are the one the summary has described already: the same A, B and C.
bool samePlant(const Plant& a, const Plant& b) { return a.A == b.A && a.B == b.B && a.C == b.C; }

/// A run of more than kCompactEntries entries: a table of max_abs_error, one row per case and
/// one column per test reference, after the plants.
constexpr std::size_t kCompactEntries = 8;

QString compactTable(const RunResult& run) {
  const Study& study = run.study->study;
  QString out;
  std::vector<const Plant*> plants;
  for (const std::size_t c : run.caseOf) {
    const Plant& plant = study.cases[c].plant;
    if (std::none_of(plants.begin(), plants.end(), [&](const Plant* p) { return samePlant(*p, plant); })) {
      plants.push_back(&plant);
      out += QStringLiteral("  plant: ") + plantSummary(analysePlant(plant)) + QLatin1Char('\n');
    }
  }
  // The columns: the test references in the order they first appear ("" for the default).
  std::vector<std::string> columns;
  for (const CaseResult& r : run.cases)
    if (std::find(columns.begin(), columns.end(), r.reference) == columns.end()) columns.push_back(r.reference);
  std::vector<std::size_t> rows;  // the first entry of each case
  for (std::size_t i = 0; i < run.cases.size(); ++i)
    if (i == 0 || run.caseOf[i] != run.caseOf[i - 1]) rows.push_back(i);
  qsizetype labelWidth = 4;
  for (const std::size_t i : rows) labelWidth = std::max<qsizetype>(labelWidth, QString::fromStdString(run.cases[i].caseLabel).size());
  labelWidth = std::min<qsizetype>(labelWidth, 32);
  const auto cell = [](const QString& text, qsizetype width) { return text.leftJustified(width, QLatin1Char(' '), true); };
  QString header = QStringLiteral("  ") + cell(QStringLiteral("case"), labelWidth) + QStringLiteral("  rank     residual   ");
  for (const std::string& column : columns)
    header += cell(column.empty() ? QStringLiteral("max_abs_error") : QString::fromStdString(column), 13) + QLatin1Char(' ');
  out += QStringLiteral("  %1 entries; max |y - y_d| in each case's window (koopinv runs show for the rest):\n").arg(run.cases.size());
  out += header.trimmed().prepend(QStringLiteral("  ")) + QLatin1Char('\n');
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t first = rows[k];
    const std::size_t end = k + 1 < rows.size() ? rows[k + 1] : run.cases.size();
    const CaseResult& head = run.cases[first];
    const bool identified = head.method == Method::koopman;
    QString line = QStringLiteral("  ") + cell(QString::fromStdString(head.caseLabel), labelWidth) + QStringLiteral("  ");
    line += cell(identified ? QStringLiteral("%1/%2").arg(head.fit.rank).arg(head.fit.singularValues.size()) : QStringLiteral("-"), 7) +
            QStringLiteral("  ");
    line += cell(identified ? QString::number(head.fit.residual, 'g', 4) : QStringLiteral("-"), 9) + QStringLiteral("  ");
    for (const std::string& column : columns) {
      QString value = QStringLiteral("-");
      for (std::size_t i = first; i < end; ++i) {
        const CaseResult& r = run.cases[i];
        if (r.reference != column) continue;
        value = r.tracking.metrics ? metricText(r.tracking.metrics->maxAbsError) : QStringLiteral("diverged");
      }
      line += cell(value, 13) + QLatin1Char(' ');
    }
    out += line.trimmed().prepend(QStringLiteral("  ")) + QLatin1Char('\n');
  }
  return out;
}

}  // namespace

QString runSummary(const RunResult& run) {
  const Study& study = run.study->study;
  QString out;
  out += QStringLiteral("%1 (seed %2)").arg(QString::fromStdString(study.name)).arg(run.seed);
  if (!study.description.empty()) out += QStringLiteral(": ") + QString::fromStdString(study.description);
  out += QLatin1Char('\n');
  if (run.cases.size() > kCompactEntries) return out + compactTable(run);
  const Plant* previous = nullptr;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    const CaseSpec& spec = study.cases[run.caseOf[i]];
    const CaseResult& result = run.cases[i];
    if (!previous || !samePlant(*previous, spec.plant)) out += QStringLiteral("  plant: ") + plantSummary(analysePlant(spec.plant)) + QLatin1Char('\n');
    previous = &spec.plant;

    const OperatorFit& fit = result.fit;
    const Eigen::Index p = fit.singularValues.size();
    const bool firstOfCase = i == 0 || run.caseOf[i - 1] != run.caseOf[i];
    if (spec.method != Method::koopman) {
      if (firstOfCase || result.reference.empty())
        out += QStringLiteral("  case %1: %2 (model-based baseline, no identification)\n")
                   .arg(QString::fromStdString(result.caseLabel), QString::fromUtf8(methodName(spec.method)));
    } else if (firstOfCase || result.reference.empty()) {
      out += QStringLiteral("  case %1: N %2, dt %3, %4 design, %5 experiments; rank %6 of %7 (threshold %8), "
                            "singular values %9 .. %10, residual %11%12\n")
                 .arg(QString::fromStdString(result.caseLabel))
                 .arg(spec.op.N)
                 .arg(spec.op.dt)
                 .arg(QString::fromUtf8(designName(result.design)))
                 .arg(result.experiments)
                 .arg(fit.rank)
                 .arg(p)
                 .arg(fit.threshold)
                 .arg(p > 0 ? QString::number(fit.singularValues(0), 'g', 4) : QStringLiteral("-"),
                      p > 0 ? QString::number(fit.singularValues(p - 1), 'g', 4) : QStringLiteral("-"),
                      QString::number(fit.residual, 'g', 4),
                      fit.lambda > 0.0 ? QStringLiteral(", ridge lambda %1").arg(fit.lambda, 0, 'g', 4) : QString());
    }
    if (!result.reference.empty()) out += QStringLiteral("   %1:\n").arg(QString::fromStdString(result.label));
    if (result.tracking.metrics) {
      QStringList metrics;
      for (const MetricField& field : kTrackingMetrics)
        metrics << QStringLiteral("%1 %2").arg(QLatin1String(field.name), metricText((*result.tracking.metrics).*field.value));
      out += QStringLiteral("    %1\n").arg(metrics.join(QStringLiteral(", ")));
    } else {
      out += QStringLiteral("    diverged at t = %1 (|u| or |y| beyond tracking.divergence_bound, or not finite)\n")
                 .arg(result.tracking.divergedAt);
    }
  }
  return out;
}

}  // namespace koopinv::app
