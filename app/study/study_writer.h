// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file study_writer.h
/// The explicit form of a study's sections (internal to app/study): every field written, the
/// defaults filled in, in the study file's names. A resolved study (`koopinv run --check`, the
/// document stored with every run) is made of these and parses back to the same Study.

#include <Eigen/Core>
#include <QJsonArray>
#include <QJsonObject>

#include "core/study.h"

namespace koopinv::app::studyfile {

/// The entries of a vector or row, as a JSON array of numbers.
template <typename Derived>
QJsonArray numbers(const Eigen::MatrixBase<Derived>& v) {
  QJsonArray json;
  for (Eigen::Index i = 0; i < v.size(); ++i) json.append(v(i));
  return json;
}

/// A matrix as an array of rows.
QJsonArray rows(const Eigen::MatrixXd& A);

QJsonObject toJson(const SineComponent& c);
QJsonObject toJson(const Reference& reference);
QJsonObject toJson(const Disturbance& d);
QJsonObject toJson(const SimulationSpec& s);
QJsonObject toJson(const RegularisationSpec& r);
/// The identification section, with its training reference written out (`reference` when the
/// section has none of its own).
QJsonObject toJson(const IdentificationSpec& id, const Reference& reference);
QJsonObject toJson(const TrackingSpec& t);

}  // namespace koopinv::app::studyfile
