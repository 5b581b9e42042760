// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file loaded_study.h
/// A study as read from its file (study_file.h parses it): core's Study with what the app keeps
/// beside it. Plain value; what runs, the store and the reports see of a study file.

#include <string>
#include <vector>

#include <QJsonObject>
#include <QString>

#include "core/study.h"

namespace koopinv::app {

struct LoadedStudy {
  Study study;          ///< cases resolved
  QJsonObject resolved; ///< the study with every default filled in; parses to the same Study
  QString source;       ///< "built-in" or the file path
  std::vector<std::string> warnings;  ///< e.g. a minimum-phase plant, as `plant: ...`
  /// Per case of `study`: whether its time series are stored ("store_series").
  std::vector<bool> storeSeries;
  /// The study's "report" member in its explicit form (report_section.h); empty without one.
  QJsonObject report;
};

}  // namespace koopinv::app
