// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Figure regression from the command line:
///
///     koopinv compare REF NEW [--tolerance RMS] [--data-tolerance ABS] [--out DIR] [--json]
///     koopinv compare --update REF NEW
///
/// REF and NEW are two PNG files, two PDF files or two directories. Directories are matched by
/// relative path, recursively (hidden files and the output folder skipped): .png and .pdf
/// figures are compared, a .json beside a figure of the same stem is its sidecar, other files
/// are listed as ignored; a figure or sidecar on one side only is missing (in NEW) or extra (in
/// NEW) and counts as a difference. The command parses its options; reports/compare/ does the
/// rest (reports/compare/figure_compare.h lists its parts).
///
/// Outputs: one verdict per figure on stdout (or --json); into DIR (default koopinv-compare/)
/// a diff image <relative path>-diff.png for every page whose pixels differ at all
/// (<relative path>-p<k>-diff.png for page k of a PDF of several pages), and index.html, the
/// self-contained summary page, written whole or not at all. Every input is read and checked
/// before anything is written: bad input (exit 2) writes nothing.
///
/// --update compares the same way, prints what it replaces, then copies each new figure that
/// differs or is missing in REF, with its sidecar, over the reference; it deletes nothing
/// (references missing in NEW are listed and kept) and writes no summary.
///
/// Exit codes: 0 everything within tolerance (and, with --update, the references updated),
/// 1 something differs, 2 bad input, 3 internal failure.

#include <QStringList>

namespace koopinv::app {

/// `arguments` is the program followed by the words after `compare`.
int compareCommand(const QStringList& arguments);

}  // namespace koopinv::app
