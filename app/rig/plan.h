// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file plan.h
/// The experiment plan of a real plant on disk: `koopinv design` writes it, `simulate-rig` and
/// `identify` read it back (docs/real-plant.md).
///
///     PLAN/experiment-NN.csv   t,u: the input of experiment NN on the study's grid
///     PLAN/manifest.json       {"format": "koopinv experiment plan", "format_version": 1,
///                               "koopinv", "study" (the resolved study of the one case),
///                               "case", "N", "dt", "r", "step", "hold", "design",
///                               "derivatives", "repetitions", "duration", "sample_times",
///                               "reading_times", "experiments": [{"file", "sha256", "input",
///                               "rows"}], "measured": {"pattern", "columns", "repetitions"}}
///     PLAN/PLAN.txt            what to apply and what to record, in plain words
///     MEASURED/experiment-NN.rep-M.csv
///                              t,y: what the rig recorded for experiment NN, repetition M
///
/// Times are written as the correctly rounded decimal of k step (gridTime), so a file reads
/// 0.49 and not 0.49000000000000005; every number is the shortest text that reads back to the
/// same double (csv_table.h).

#include <cstddef>

#include <Eigen/Core>
#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "app/study/study_file.h"
#include "core/identification.h"

namespace koopinv::app {

/// The manifest's file name.
inline const QString kManifest = QStringLiteral("manifest.json");

/// Times in a CSV match a grid time within this relative tolerance (17 significant digits
/// read back exactly; a hand-made file may carry a little round-off).
inline constexpr double kTimeTolerance = 1e-9;

/// t_k = k h, computed as k / (1 / h) when 1 / h is a whole number (0.01, 0.005, 0.25, ...): the
/// correctly rounded decimal time, so the files read 0.49 and not 0.49000000000000005.
double gridTime(Eigen::Index k, double step);

/// "experiment-NN.csv" of experiment e (1-based) of `count`, NN at least two digits.
QString experimentFile(int e, int count);

/// "experiment-NN.rep-M.csv": the measured output of experiment e, repetition m (1-based).
QString measuredFile(int e, int count, int repetition);

/// The resolved study with only case `index`: what a plan, and a measured run, stand for.
QJsonObject singleCaseDocument(const LoadedStudy& loaded, std::size_t index);

/// A plan read back from its folder.
struct Plan {
  QString directory;
  QJsonObject manifest;
  LoadedStudy study;
  CaseSpec spec;
  ExperimentPlan experiments;
  QStringList files;  ///< the experiment files, in order
};

/// Reads DIR/manifest.json and checks it against the study it carries; with `checkFiles` also
/// the experiment files against their SHA-256. Every problem is an InputError naming the file.
Plan readPlan(const QString& directory, bool checkFiles);

/// The inputs of the plan's experiments as its CSV files hold them: experiments x (lastStep + 1).
Eigen::MatrixXd planInputs(const Plan& plan);

/// Writes the plan of case `index` of `loaded` into the new or empty folder `out` (the option
/// --out), whole or not at all: one CSV per experiment, manifest.json and PLAN.txt. Returns the
/// experiments as planned.
ExperimentPlan writePlan(const QString& out, const LoadedStudy& loaded, std::size_t index);

}  // namespace koopinv::app
