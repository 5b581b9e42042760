// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file sweep.h
/// Sweeps and the choice of stored series (internal to app/study).
///
/// A "sweep" ({"operator.N": [2, 4], "operator.dt": [0.25, 0.5]}) turns every case into one
/// case per combination of the values, the first axis slowest, labelled by them ("N=2 dt=0.25");
/// a point's values override the case as a case overrides the study. At most 100000 points.

#include <vector>

#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "app/study/json_reader.h"

namespace koopinv::app::studyfile {

/// One axis of a sweep: the case field (a dotted path) and its values.
struct SweepAxis {
  QString path;
  QJsonArray values;
};

/// The axes of "sweep" at `node` (none when it is missing), each a case field and its values.
std::vector<SweepAxis> sweepAxes(const Node& node);

/// One point of a sweep: its override and its label ("N=20 dt=0.5").
struct SweepPoint {
  QJsonObject override;
  QString label;
};

/// Every point of the axes, the first axis slowest.
std::vector<SweepPoint> sweepPoints(const std::vector<SweepAxis>& axes);

/// Which cases keep their series ("store_series" at `node`): "all", "none", a list of labels,
/// or by default all cases, or for a sweep (`swept`) a handful spread over it (the first and
/// last among them). One flag per label of `labels`.
std::vector<bool> storedSeries(const Node& node, const QStringList& labels, bool swept);

}  // namespace koopinv::app::studyfile
