// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/rig/trajectory.h"

#include <algorithm>

#include <QStringList>

#include "app/rig/csv_table.h"
#include "app/rig/measurements.h"
#include "common/errors.h"
#include "core/differentiator.h"
#include "core/number_text.h"
#include "core/simulation.h"

namespace koopinv::app {
namespace {

/// The first grid time at which y_d leaves its first value.
double firstMove(const Eigen::RowVectorXd& y, double first, double step) {
  for (Eigen::Index k = 1; k < y.size(); ++k)
    if (y(k) != y(0)) return first + static_cast<double>(k - 1) * step;
  return first + static_cast<double>(y.size() - 1) * step;
}

}  // namespace

Trajectory csvTrajectory(const QString& path, int r, double dt) {
  QStringList derivatives;
  for (int i = 1; i <= r; ++i) derivatives << QStringLiteral("y_d%1").arg(i);
  const CsvTable table = readCsv(path, {QStringLiteral("t"), QStringLiteral("y_d")}, derivatives);
  if (table.rows() < 2) throw InputError(path, QStringLiteral("expected at least two samples of y_d, got %1").arg(table.rows()));
  const std::vector<double>& t = table.column(QStringLiteral("t"));
  Trajectory trajectory;
  trajectory.first = t.front();
  trajectory.step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(t[1] > t[0]))
    throw InputError(QStringLiteral("%1:%2").arg(path).arg(table.lines[1]),
                     QStringLiteral("expected times increasing, got t = %1 after %2")
                         .arg(QString::fromStdString(numberText(t[1])), QString::fromStdString(numberText(t[0]))));
  checkedGrid(table, trajectory.step, QStringLiteral("the file's step"));
  if (wholeSteps(dt, trajectory.step) < 1)
    throw InputError(path, QStringLiteral("expected a time step that divides dt = %1 (the operator's shift), got %2")
                               .arg(QString::fromStdString(numberText(dt)), QString::fromStdString(numberText(trajectory.step))));
  trajectory.times = t;
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  const std::vector<double>& yd = table.column(QStringLiteral("y_d"));
  const Eigen::RowVectorXd y = Eigen::Map<const Eigen::RowVectorXd>(yd.data(), n);
  QStringList missing;
  for (const QString& name : derivatives)
    if (!table.has(name)) missing << name;
  if (missing.isEmpty()) {
    trajectory.values.resize(r + 1, n);
    trajectory.values.row(0) = y;
    for (int i = 1; i <= r; ++i) {
      const std::vector<double>& column = table.column(derivatives[i - 1]);
      trajectory.values.row(i) = Eigen::Map<const Eigen::RowVectorXd>(column.data(), n);
    }
  } else {
    if (missing.size() != derivatives.size())
      throw InputError(QStringLiteral("%1:1").arg(path), QStringLiteral("expected all of the derivative columns %1 or none, got %2 without %3")
                                                         .arg(derivatives.join(QLatin1Char(',')), table.header.join(QLatin1Char(',')), missing.join(QLatin1Char(','))));
    const int degree = std::max(3, r + 1);
    const int halfWidth = degree + 2;
    trajectory.values = smoothedDerivatives(y, trajectory.step, r, degree, halfWidth);
    trajectory.warning = QStringLiteral("%1: no derivative columns %2: the derivatives of y_d are estimated by a Savitzky-Golay "
                                        "differentiator (a polynomial of degree %3 fitted over %4 samples, %5 s); give the columns for exact ones")
                 .arg(path, derivatives.join(QLatin1Char(',')))
                 .arg(degree)
                 .arg(2 * halfWidth + 1)
                 .arg(QString::fromStdString(numberText(2 * halfWidth * trajectory.step)));
  }
  trajectory.moves = firstMove(y, trajectory.first, trajectory.step);
  return trajectory;
}

}  // namespace koopinv::app
