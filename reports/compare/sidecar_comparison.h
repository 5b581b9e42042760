// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file sidecar_comparison.h
/// Two figures compared by the data they plot: their sidecars (reports/base/sidecar.h). The data
/// check tells "the numbers changed" apart from "only the rasterisation changed" (a new font,
/// FreeType, Qt or QCustomPlot, another machine).
///
/// The sidecars' series are matched by name. "identical": the same names, and every series'
/// count and sha256 equal. "within tolerance": the same names and counts, and
/// max |a_i - b_i| <= the data tolerance for every series (default 0: exact; a NaN against a
/// number is an infinite difference, NaN against NaN none). Otherwise "differs", with, for each
/// differing series, its largest |a_i - b_i|, the index i where it is (and the time, when the
/// figure plots a series "<label>: t" of the same length), both values and how many values
/// differ; series added and removed; a changed count. The other fields of the sidecar (runs,
/// renderer, font, qt_version, qcustomplot_version, rasteriser, png_size, caption, ...) are
/// compared too and reported as notes: they explain a pixel change without a data change, and
/// are not differences by themselves.

#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <QByteArray>
#include <QJsonObject>
#include <QString>

#include "reports/base/sidecar.h"

namespace koopinv::reports {

/// One series of a sidecar that differs from the reference's.
struct SeriesDifference {
  enum class Change { values, count, added, removed };
  QString name;
  Change change = Change::values;
  qint64 referenceCount = 0, newCount = 0;
  double maxAbsDifference = 0.0;  ///< values: the largest |a_i - b_i| (infinite for NaN against a number)
  qint64 index = -1;              ///< values: where it is
  double referenceValue = 0.0, newValue = 0.0;  ///< values: a_i and b_i there
  std::optional<double> t;        ///< values: the time at that index, when the figure plots one
  qint64 differingValues = 0;     ///< values: how many a_i != b_i
};

/// A field of the sidecar other than its series that differs: a note, not a difference.
struct SidecarNote {
  /// Values as compact JSON text, at most 100 characters (longer ones end in "..."); a field
  /// one side lacks is "(absent)".
  QString field, reference, candidate;
};

enum class DataVerdict { identical, withinTolerance, differs };

/// "identical", "within tolerance", "differs".
QString dataVerdictName(DataVerdict verdict);

struct DataComparison {
  DataVerdict verdict = DataVerdict::identical;
  double dataTolerance = 0.0;
  qsizetype seriesCompared = 0;    ///< series present on both sides
  double maxAbsDifference = 0.0;   ///< over the series present on both sides with equal counts
  std::vector<SeriesDifference> differences;  ///< beyond the tolerance, changed counts, added, removed
  std::vector<SidecarNote> notes;  ///< the fields that explain a change of pixels first
};

/// Compares two sidecars read by readSidecar. `dataTolerance` >= 0 is absolute. Throws
/// InputError (sidecarSeries) when either is not a sidecar.
DataComparison compareSidecars(const QJsonObject& reference, const QJsonObject& candidate, double dataTolerance);

/// A sidecar document and its series (sidecarSeries), decoded when first asked for, once, on
/// any thread. `where` names it in the messages of sidecarSeries.
class CheckedSidecar {
 public:
  CheckedSidecar(QJsonObject document, QString where);
  const QJsonObject& document() const { return document_; }
  /// Throws what sidecarSeries throws.
  const std::vector<SidecarSeries>& series() const;

 private:
  QJsonObject document_;
  QString where_;
  mutable std::once_flag decoded_;
  mutable std::vector<SidecarSeries> series_;
};

/// The same comparison, of sidecars that may have been decoded already. One sidecar against
/// itself (the same object, as SidecarCache gives for two files of one content) is identical,
/// every series compared and no note, without decoding: it must have been checked (readSidecar).
DataComparison compareSidecars(const CheckedSidecar& reference, const CheckedSidecar& candidate, double dataTolerance);

/// The sidecars of one comparison of REF and NEW, each read once although a PNG and a PDF
/// figure share theirs, and parsed and decoded once for every content (REF and NEW often hold
/// the same bytes). Safe to use from several threads at once.
class SidecarCache {
 public:
  /// readSidecar(path), one object for every path of the same bytes; throws what readSidecar
  /// throws, every time it is asked.
  std::shared_ptr<const CheckedSidecar> read(const QString& path);

 private:
  struct Slot {
    std::once_flag once;
    std::shared_ptr<const CheckedSidecar> sidecar;
    std::exception_ptr error;
  };
  std::mutex mutex_;
  std::map<QString, std::shared_ptr<Slot>> byPath_;
  std::map<QByteArray, std::shared_ptr<const CheckedSidecar>> byContent_;
};

}  // namespace koopinv::reports
