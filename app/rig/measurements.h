// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file measurements.h
/// Reading what a rig measured (internal to the real-plant commands): a CSV column at the
/// plan's grid times, exactly or interpolated, and the measured files of one repetition of a
/// plan, checked against what the plan asks for. Every problem is an InputError naming the file
/// (and line).

#include <vector>

#include <Eigen/Core>
#include <QJsonArray>
#include <QString>

#include "app/rig/csv_table.h"
#include "app/rig/plan.h"
#include "core/work_pool.h"

namespace koopinv::app {

/// The values of `table`'s column `name` at the grid times k step (k in `steps`), exactly or,
/// when `interpolate`, linearly between samples. The times must increase.
Eigen::RowVectorXd valuesAt(const CsvTable& table, const QString& name, const std::vector<Eigen::Index>& steps,
                            double step, bool interpolate);

/// The times of `table` (column t), which must lie on a uniform grid of `step` from any start;
/// `whose` names the step in the message ("simulation.step", "the file's step").
std::vector<double> checkedGrid(const CsvTable& table, double step, const QString& whose = QStringLiteral("simulation.step"));

/// Refuses a file experiment-*.rep-*.csv in `measured` that the plan does not ask for (it would
/// be silently dropped).
void refuseUnexpectedMeasurements(const Plan& plan, const QString& measured);

/// The readings of repetition `m` (1-based) from `measured`: every experiment's
/// experiment-NN.rep-m.csv read at the plan's reading times, experiments() x
/// readingSteps(plan).size(). Appends {"file", "sha256"} of each file read to `files`.
Eigen::MatrixXd measuredReadings(const Plan& plan, const QString& measured, int m, bool interpolate, QJsonArray& files);

/// measuredReadings of every repetition m = 1..M, in order, the files read and parsed on `pool`
/// (its threads and the caller's; none: the caller alone): the same matrices bit for bit and the
/// same `files`, whatever the threads. When files cannot be used, the problem thrown is the one
/// measuredReadings(1), (2), ... would meet first.
std::vector<Eigen::MatrixXd> allMeasuredReadings(const Plan& plan, const QString& measured, bool interpolate, QJsonArray& files,
                                                 WorkPool* pool);

}  // namespace koopinv::app
