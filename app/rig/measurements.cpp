// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/rig/measurements.h"

#include <algorithm>
#include <cmath>

#include <QDir>
#include <QFileInfo>
#include <QJsonObject>

#include "common/files.h"
#include "core/number_text.h"

namespace koopinv::app {

Eigen::RowVectorXd valuesAt(const CsvTable& table, const QString& name, const std::vector<Eigen::Index>& steps,
                            double step, bool interpolate) {
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  const std::vector<double>& y = table.column(name);
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(QStringLiteral("%1:%2").arg(table.path).arg(table.lines[i]),
                       QStringLiteral("expected times increasing, got t = %1 after %2")
                           .arg(QString::fromStdString(numberText(t[i])), QString::fromStdString(numberText(t[i - 1]))));
  Eigen::RowVectorXd values(static_cast<Eigen::Index>(steps.size()));
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double time = gridTime(steps[i], step);
    const double tolerance = kTimeTolerance * std::max(1.0, std::abs(time));
    const auto upper = std::lower_bound(t.begin(), t.end(), time - tolerance);
    const std::size_t at = static_cast<std::size_t>(upper - t.begin());
    if (at < t.size() && std::abs(t[at] - time) <= tolerance) {
      values(static_cast<Eigen::Index>(i)) = y[at];
      continue;
    }
    const QString covered = QStringLiteral("the file covers [%1, %2]")
                                .arg(QString::fromStdString(numberText(t.front())), QString::fromStdString(numberText(t.back())));
    if (at == 0 || at == t.size())
      throw InputError(table.path, QStringLiteral("no sample at t = %1, which the identification reads (%2; the plan reads from %3 to %4)")
                                       .arg(QString::fromStdString(numberText(time)), covered,
                                            QString::fromStdString(numberText(gridTime(steps.front(), step))),
                                            QString::fromStdString(numberText(gridTime(steps.back(), step)))));
    if (!interpolate)
      throw InputError(table.path, QStringLiteral("no sample at t = %1, which the identification reads (the nearest are t = %2 and %3); "
                                                  "record on the plan's grid, or pass --interpolate to interpolate linearly")
                                       .arg(QString::fromStdString(numberText(time)), QString::fromStdString(numberText(t[at - 1])),
                                            QString::fromStdString(numberText(t[at]))));
    const double weight = (time - t[at - 1]) / (t[at] - t[at - 1]);
    values(static_cast<Eigen::Index>(i)) = y[at - 1] + weight * (y[at] - y[at - 1]);
  }
  return values;
}

std::vector<double> checkedGrid(const CsvTable& table, double step, const QString& whose) {
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double expected = t.front() + static_cast<double>(k) * step;
    if (std::abs(t[k] - expected) > kTimeTolerance * std::max(1.0, std::abs(expected)))
      throw InputError(QStringLiteral("%1:%2").arg(table.path).arg(table.lines[k]),
                       QStringLiteral("expected t = %1 (a uniform grid of %2 = %3 s), got %4")
                           .arg(QString::fromStdString(numberText(expected)), whose, QString::fromStdString(numberText(step)),
                                QString::fromStdString(numberText(t[k]))));
  }
  return t;
}

void refuseUnexpectedMeasurements(const Plan& plan, const QString& measured) {
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  QStringList expected;
  for (int m = 1; m <= p.repetitions; ++m)
    for (int e = 1; e <= count; ++e) expected << measuredFile(e, count, m);
  for (const QString& found : QDir(measured).entryList({QStringLiteral("experiment-*.rep-*.csv")}, QDir::Files, QDir::Name))
    if (!expected.contains(found))
      throw InputError(QDir(measured).filePath(found),
                       QStringLiteral("not in the plan (%1 experiment(s) x %2 repetition(s)): koopinv would ignore it; remove it, "
                                      "or design the plan with the repetitions you recorded")
                           .arg(count)
                           .arg(p.repetitions));
}

namespace {

/// One measured file read: the plan's readings of it, and its {"file", "sha256"}.
struct MeasuredFile {
  Eigen::RowVectorXd readings;
  QJsonObject file;
};

/// experiment-NN.rep-m.csv of experiment e (1-based) read at the reading steps `read`.
MeasuredFile measuredFileOf(const Plan& plan, const QString& measured, int e, int m, const std::vector<Eigen::Index>& read,
                            bool interpolate) {
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const QString path = QDir(measured).filePath(measuredFile(e, count, m));
  if (!QFileInfo::exists(path))
    throw InputError(path, QStringLiteral("missing: expected the measured output of experiment %1 (%2), repetition %3 of %4")
                               .arg(e)
                               .arg(plan.files[e - 1])
                               .arg(m)
                               .arg(p.repetitions));
  const QByteArray bytes = readWholeFile(path);
  const CsvTable table = parseCsv(bytes, path, {QStringLiteral("t"), QStringLiteral("y")});
  MeasuredFile result;
  result.readings = valuesAt(table, QStringLiteral("y"), read, p.step, interpolate);
  result.file = QJsonObject{{QStringLiteral("file"), QFileInfo(path).fileName()}, {QStringLiteral("sha256"), sha256Hex(bytes)}};
  return result;
}

}  // namespace

Eigen::MatrixXd measuredReadings(const Plan& plan, const QString& measured, int m, bool interpolate, QJsonArray& files) {
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const std::vector<Eigen::Index> read = readingSteps(p);
  Eigen::MatrixXd readings(count, static_cast<Eigen::Index>(read.size()));
  for (int e = 1; e <= count; ++e) {
    const MeasuredFile file = measuredFileOf(plan, measured, e, m, read, interpolate);
    readings.row(e - 1) = file.readings;
    files.append(file.file);
  }
  return readings;
}

std::vector<Eigen::MatrixXd> allMeasuredReadings(const Plan& plan, const QString& measured, bool interpolate, QJsonArray& files,
                                                 WorkPool* pool) {
  const ExperimentPlan& p = plan.experiments;
  const int count = p.experiments();
  const std::vector<Eigen::Index> read = readingSteps(p);
  const std::size_t tasks = static_cast<std::size_t>(p.repetitions) * static_cast<std::size_t>(count);
  // File i is experiment i % count + 1 of repetition i / count + 1: the order measuredReadings
  // reads them in, repetition after repetition. Every file is read by one body; a file after one
  // that failed is not needed, and the failure first in that order is the one thrown.
  std::vector<MeasuredFile> results(tasks);
  forEachInOrder(pool, tasks, [&](std::size_t i) {
    const int e = static_cast<int>(i % static_cast<std::size_t>(count)) + 1;
    const int m = static_cast<int>(i / static_cast<std::size_t>(count)) + 1;
    results[i] = measuredFileOf(plan, measured, e, m, read, interpolate);
  });
  std::vector<Eigen::MatrixXd> readings(static_cast<std::size_t>(p.repetitions),
                                        Eigen::MatrixXd(count, static_cast<Eigen::Index>(read.size())));
  for (std::size_t i = 0; i < tasks; ++i) {
    readings[i / static_cast<std::size_t>(count)].row(static_cast<Eigen::Index>(i % static_cast<std::size_t>(count))) = results[i].readings;
    files.append(results[i].file);
  }
  return readings;
}

}  // namespace koopinv::app
