// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file directory_comparison.h
/// REF against NEW, as `koopinv compare` is given them: two PNG files, two PDF files or two
/// directories. Directories are matched by relative path, recursively (hidden files and the
/// output folder skipped): .png and .pdf figures are compared (figure_comparison.h), a .json
/// beside a figure of the same stem is its sidecar, other files are listed as ignored; a figure
/// or sidecar on one side only is missing (in NEW) or extra (in NEW) and counts as a difference.

#include <optional>
#include <vector>

#include <QByteArray>
#include <QString>
#include <QStringList>

#include "reports/compare/figure_comparison.h"

namespace koopinv::reports {

/// One figure of REF and NEW: compared, or present on one side only.
struct SummaryEntry {
  enum class Status { differs, withinTolerance, identical, missingInNew, extraInNew };

  QString path;  ///< relative to REF and NEW (or the file name)
  Status status = Status::identical;
  std::optional<FigureComparison> comparison;  ///< when both sides have it
  QString onlySidePath;                        ///< missing/extra: the file on the side that has it
  std::vector<QByteArray> onlySide;            ///< missing/extra: its pages, PNG (when images are kept)
};

/// The word of a status in the text, the JSON and the summary page: "differs", "within
/// tolerance", "identical", "missing in NEW", "extra in NEW".
QString statusName(SummaryEntry::Status status);

/// REF and NEW compared.
struct ComparisonSummary {
  QString reference, candidate;  ///< REF and NEW as given
  double tolerance = kDefaultTolerance;
  double dataTolerance = 0.0;
  bool directories = false;           ///< REF and NEW are directories (else two files)
  std::vector<SummaryEntry> entries;  ///< differing first, then missing, extra, within tolerance, identical
  QStringList missingFiles, extraFiles, ignoredFiles;  ///< relative paths (a file's name for two files)
};

/// Whether anything differs, is missing or is extra: `koopinv compare` exits 1.
bool anyDifference(const ComparisonSummary& summary);

/// Whether a path names a figure: it ends in .png or .pdf (in any case).
bool isFigurePath(const QString& path);

/// A figure to compare, or present on one side only.
struct FigurePair {
  QString path;                  ///< relative to REF and NEW (directories) or the file name
  QString reference, candidate;  ///< the full paths
  bool inReference = true, inNew = true;
};

/// The files of two directories, matched.
struct DirectoryPairing {
  std::vector<FigurePair> figures;  ///< every .png and .pdf of either side, in natural order (fig2 before fig10)
  QStringList missing, extra;       ///< figures and sidecars on the reference's side only / on the new side only
  QStringList ignored;              ///< other files; "<path> (REF only)" or "<path> (NEW only)" when on one side
};

/// Matches the files under `reference` and `candidate` by relative path. Hidden files and
/// anything inside `skip` (an absolute, clean path; empty for none) are left out. A reference
/// that is not a directory has no files (--update into a folder that does not exist yet).
DirectoryPairing pairDirectories(const QString& reference, const QString& candidate, const QString& skip);

/// Compares REF with NEW: checks what they are (NEW first), pairs two directories
/// (pairDirectories) and compares every figure present on both sides; a figure on one side
/// only has its pages read and checked (and kept as PNG when options.keepImages). With
/// `referenceMayBeMissing` (--update), a REF that does not exist is taken to be of NEW's kind,
/// with no files. Entries come differing first. Throws InputError: a path missing, not a figure,
/// of another kind than the other, or any figure or sidecar that cannot be compared.
ComparisonSummary compareInputs(const QString& reference, const QString& candidate, const CompareOptions& options,
                                const QString& skip, bool referenceMayBeMissing);

}  // namespace koopinv::reports
