// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file report.h
/// A report: every run of one invocation, drawn from what was stored. The app loads the runs
/// from the database into these plain values; nothing here recomputes a study.
///
/// Contents of report.pdf: a title page (runs, ids, seeds, dates, code version), the plant
/// (equations, poles, zeros with the right-half-plane ones marked, relative degree, gains), the
/// settings, for the studies beyond the paper's their summary pages (pages/pages.h: the methods
/// compared on the test references, the two designs compared, Theorem 2 over noise levels), the
/// identification diagnostics and the metrics per case (with the study's claim, when its
/// "report" member states one), the figures (vectors, two to a page), and a reproducibility
/// block (the commands that replay each run, library versions, host). Pages are numbered; text
/// is selectable.
///
/// Figures, in order (figN-<kind>, numbered in this order, figure_list.h): first the figures a
/// study's "report" member captions (StudyPresentation: the paper's Figures 1-3 for the
/// paper's studies: the disturbed tracking, its error, the Monte Carlo errors); the N x dt sweeps
/// (sweep, surface); the sweeps over M of every run of a study (noise-sweep); then per study the
/// tracking and error figures not yet shown: for a run whose entries carry test references one
/// pair per reference with every case on it (reference-tracking, reference-error), otherwise one
/// pair per case (tracking, error); the ridge trade-off of every regularised case
/// (regularisation); then the identification diagnostics (identification) of every case, once
/// per case for a run with test references, none for a model-based baseline; a run with more
/// than 8 identified cases draws 4 representative ones (evenly spaced in the study's order: the
/// first, the last and two between) and says so in a note. The first run of each study is the
/// one drawn; the others give spreads.
///
/// The tables of every entry (identification, tracking metrics) list each run's entries, except:
/// a sweep over M (base/figure_views.h, repetitionSweepOf) over several runs is summarised per
/// noise level, the median over the runs per M (pages/pages.h); another study with more than 40
/// entries over several runs lists its first run, with a note.
///
/// A run identified from measured files (koopinv identify: a measurement, nothing tracked) has
/// its identification only: the title page says where the files came from, the metrics table
/// says that nothing was tracked, and the reproducibility block gives the identify command.

#include <QString>
#include <QStringList>

#include "reports/base/report_model.h"

namespace koopinv::reports {

/// Writes into `directory`: report.pdf and each figure as <figure>.pdf (pdf), each figure as
/// <figure>.png (png), or all of them (all); and beside each figure its sidecar <figure>.json
/// (the runs, the plotted series with their hash and values, the software that drew it). Returns the files written, report.pdf
/// first. Throws std::runtime_error when a file cannot be written.
QStringList renderReport(const Report& report, const QString& directory, FigureFormats formats);

}  // namespace koopinv::reports
