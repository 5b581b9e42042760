// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report_model.h
/// The report model: every run of one report as it was stored, plain values the app loads from
/// the run database (app/report/report_builder.h). Figures and pages are drawn from these alone;
/// nothing here recomputes a study.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <QDateTime>
#include <QString>
#include <QStringList>

#include "common/provenance.h"
#include "core/study.h"

namespace koopinv::reports {

/// What a study's report says beyond its numbers: the study file's optional "report" member
/// (docs/study-files.md). Empty for a study without one.
struct StudyPresentation {
  /// Caption prefixes ("After the paper's Figure 1") of the tracking, error and Monte Carlo
  /// figures; a study that names one has its figures drawn before the others'.
  QString trackingCaption, errorCaption, monteCarloCaption;
  /// The claim each entry is checked against in the metrics table.
  enum class Claim {
    none,                 ///< "-"
    maxError,             ///< max |y - y_d| <= bound: holds or fails
    relativeBound,        ///< below bound x max |y_d| at the sample times, for C x, on the grid
    fallsWithRepetitions  ///< the error falls from one entry (M) to the next
  };
  Claim claim = Claim::none;
  double bound = 0.0;
  QString claimText;     ///< the claim in words
  QString claimHeading;  ///< the heading of the claims column ("the paper's claim")
  QString note;       ///< a paragraph after the metrics table

  bool draws() const { return !trackingCaption.isEmpty() || !errorCaption.isEmpty(); }
};

/// Where the files of a run identified from measurements came from (StoredRun::measurement).
struct Measurement {
  QString plan;              ///< the plan's folder (manifest.json, experiment-NN.csv)
  QString measured;          ///< the folder of the measured outputs
  bool interpolated = false; ///< y read between samples (identify --interpolate)
  int files = 0;             ///< measured files read
  int experiments = 0;       ///< of the plan
  int repetitions = 1;       ///< of each experiment
};

struct ReportRun {
  std::int64_t id = 0;
  QString study, description, source;
  std::uint64_t seed = 0;
  QString replay;          ///< a command that replays it
  RunProvenance provenance;  ///< when, where and with what it was computed (and the command)
  std::vector<std::pair<QString, QString>> settings;  ///< the resolved study, by JSON path
  std::vector<CaseSpec> specs;      ///< per entry (case, test reference): entrySpec
  std::vector<CaseResult> results;  ///< per entry, with the series
  /// Per entry: false for an entry stored before koopinv computed warnings (its warnings are
  /// not known, not none). Empty: every entry was diagnosed.
  std::vector<bool> diagnosed;
  std::optional<Measurement> measurement;  ///< koopinv identify's runs only
  StudyPresentation presentation;          ///< the study's "report" member
};

struct Report {
  QString name;          ///< the study's name, or "paper" for the three paper studies
  QString software;      ///< "koopinv <version> (<git describe>)", recorded in the figures' sidecars
  QString databasePath;  ///< where the runs are stored
  std::vector<ReportRun> runs;
};

/// The files of a report: report.pdf and the figures as PDF, the figures as PNG, or all.
enum class FigureFormats { pdf, png, all };

}  // namespace koopinv::reports
