// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file trajectory.h
/// A desired trajectory read from a CSV file (`koopinv feedforward --reference y.csv`): columns
/// t,y_d on a uniform grid whose step divides the operator's dt, with optional derivative
/// columns y_d1..y_dr. Without them the derivatives are estimated by a Savitzky-Golay
/// differentiator (core/differentiator.h), and the trajectory says so in `warning`.

#include <vector>

#include <Eigen/Core>
#include <QString>

namespace koopinv::app {

/// The trajectory to track on a uniform grid: y_d and its derivatives 1..r at t_k = first + k h.
struct Trajectory {
  double first = 0.0, step = 0.0;
  std::vector<double> times;  ///< the file's own times
  Eigen::MatrixXd values;  ///< (r + 1) x n
  double moves = 0.0;      ///< when it starts to move
  QString warning;         ///< set when the derivatives were estimated, not read
};

/// The trajectory in `path` for an operator of relative degree r and shift dt. Throws InputError
/// naming the file (and line).
Trajectory csvTrajectory(const QString& path, int r, double dt);

}  // namespace koopinv::app
