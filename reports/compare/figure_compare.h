// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file figure_compare.h
/// Figure regression: a figure file against its reference, by its pixels and, when both have a
/// sidecar (<stem>.json, written by renderReport), by the data it plots. The data check tells
/// "the numbers changed" apart from "only the rasterisation changed" (a new font, FreeType, Qt or
/// QCustomPlot, another machine). One header a job:
///
///   figure_file.h           PNG and PDF files checked on opening, PDF pages rasterised (kPdfDpi)
///   pixel_comparison.h      the RMS and the other pixel metrics, the diff image
///   sidecar_comparison.h    the data verdicts of two sidecars, and their notes
///   figure_comparison.h     two figure files compared and described; kDefaultTolerance and its calibration
///   directory_comparison.h  REF and NEW: files or directories, paired by relative path
///   comparison_text.h       the text and JSON that `koopinv compare` prints
///   comparison_folder.h     the output folder: diff images and the summary page
///   summary_page.h          the summary page, index.html
///   update_plan.h           --update: what is replaced, and the copies
///
/// The sidecar format itself, written and read, is reports/base/sidecar.h's.

#include "reports/compare/comparison_folder.h"
#include "reports/compare/comparison_text.h"
#include "reports/compare/directory_comparison.h"
#include "reports/compare/figure_comparison.h"
#include "reports/compare/figure_file.h"
#include "reports/compare/pixel_comparison.h"
#include "reports/compare/sidecar_comparison.h"
#include "reports/compare/summary_page.h"
#include "reports/compare/update_plan.h"
