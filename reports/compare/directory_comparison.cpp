// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/directory_comparison.h"

#include <algorithm>
#include <optional>
#include <set>
#include <thread>

#include <QCollator>
#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QLocale>

#include "common/errors.h"
#include "core/work_pool.h"
#include "reports/base/figure_export.h"
#include "reports/base/sidecar.h"

namespace koopinv::reports {
namespace {

[[noreturn]] void badInput(const QString& message) { throw InputError(QString(), message); }

enum class InputKind { directory, png, pdf };

QString kindPhrase(InputKind kind, const QString& path) {
  switch (kind) {
    case InputKind::directory: return QStringLiteral("a directory (%1)").arg(path);
    case InputKind::png: return QStringLiteral("a PNG file (%1)").arg(path);
    case InputKind::pdf: return QStringLiteral("a PDF file (%1)").arg(path);
  }
  return path;
}

/// What REF or NEW is; throws InputError for a missing path or a file that is not a figure.
InputKind inputKind(const QString& path) {
  const QFileInfo info(path);
  if (!info.exists()) badInput(QStringLiteral("%1: no such file or directory").arg(path));
  if (info.isDir()) return InputKind::directory;
  try {
    return figureKindOf(path) == FigureKind::png ? InputKind::png : InputKind::pdf;
  } catch (const FigureFileError& error) {
    badInput(QString::fromUtf8(error.what()));
  }
}

/// A path relative to a root: "sub/fig1.png".
QString joined(const QString& root, const QString& relative) { return QDir(root).filePath(relative); }

/// Sorts paths in natural order: fig2 before fig10.
void naturalSort(QStringList& paths) {
  QCollator collator{QLocale(QLocale::English)};
  collator.setNumericMode(true);
  std::sort(paths.begin(), paths.end(), [&](const QString& a, const QString& b) {
    const int order = collator.compare(a, b);
    return order != 0 ? order < 0 : a < b;
  });
}

/// Every file under `root`, relative to it; hidden files and anything inside `skip` (the
/// output folder, when it lies inside) left out.
QStringList filesUnder(const QString& root, const QString& skip) {
  QStringList files;
  const QDir base(QFileInfo(root).absoluteFilePath());
  QDirIterator it(base.path(), QDir::Files | QDir::NoDotAndDotDot, QDirIterator::Subdirectories);
  while (it.hasNext()) {
    const QString absolute = QFileInfo(it.next()).absoluteFilePath();
    if (!skip.isEmpty() && absolute.startsWith(skip + QLatin1Char('/'))) continue;
    files << base.relativeFilePath(absolute);
  }
  return files;
}

/// The pages of a figure that is on one side only, read and checked, for the summary page.
std::vector<QByteArray> pagesOf(const QString& path, bool keepImages) {
  const FigureFile file(path);
  std::vector<QByteArray> pages;
  for (int i = 0; i < file.pageCount(); ++i) {
    const QImage image = file.page(i);
    if (keepImages) pages.push_back(file.kind() == FigureKind::png ? file.bytes() : encodePng(image));
  }
  return pages;
}

SummaryEntry::Status statusOf(const FigureComparison& c) {
  if (c.differs) return SummaryEntry::Status::differs;
  if (c.pixelsIdentical && (!c.data || c.data->verdict == DataVerdict::identical)) return SummaryEntry::Status::identical;
  return SummaryEntry::Status::withinTolerance;
}

/// The order of the entries: differing first.
int rank(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return 0;
    case SummaryEntry::Status::missingInNew: return 1;
    case SummaryEntry::Status::extraInNew: return 2;
    case SummaryEntry::Status::withinTolerance: return 3;
    case SummaryEntry::Status::identical: return 4;
  }
  return 5;
}

SummaryEntry entryOf(const FigurePair& pair, const CompareOptions& options, WorkPool* pool, SidecarCache& sidecars) {
  SummaryEntry entry;
  entry.path = pair.path;
  if (pair.inReference && pair.inNew) {
    entry.comparison = compareFigureFiles(pair.reference, pair.candidate, options, pool, &sidecars);
    entry.status = statusOf(*entry.comparison);
  } else {
    entry.status = pair.inReference ? SummaryEntry::Status::missingInNew : SummaryEntry::Status::extraInNew;
    entry.onlySidePath = pair.inReference ? pair.reference : pair.candidate;
    entry.onlySide = pagesOf(entry.onlySidePath, options.keepImages);
  }
  return entry;
}

/// The figures compared on a pool of options.threads threads (0: one per core), pages of one
/// figure too: the entries in the order of `figures`, the same whatever the threads. Of figures
/// that cannot be compared, the first one's problem is thrown, as when compared one by one.
std::vector<SummaryEntry> entriesOf(const std::vector<FigurePair>& figures, const CompareOptions& options) {
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::optional<WorkPool> pool;
  if (threads > 1 && !figures.empty()) pool.emplace(threads);
  WorkPool* const used = pool ? &*pool : nullptr;
  SidecarCache sidecars;
  std::vector<SummaryEntry> entries(figures.size());
  forEachInOrder(used, figures.size(), [&](std::size_t i) { entries[i] = entryOf(figures[i], options, used, sidecars); });
  return entries;
}

}  // namespace

QString statusName(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return QStringLiteral("differs");
    case SummaryEntry::Status::withinTolerance: return QStringLiteral("within tolerance");
    case SummaryEntry::Status::identical: return QStringLiteral("identical");
    case SummaryEntry::Status::missingInNew: return QStringLiteral("missing in NEW");
    case SummaryEntry::Status::extraInNew: return QStringLiteral("extra in NEW");
  }
  return QString();
}

bool anyDifference(const ComparisonSummary& summary) {
  if (!summary.missingFiles.isEmpty() || !summary.extraFiles.isEmpty()) return true;
  return std::any_of(summary.entries.begin(), summary.entries.end(), [](const SummaryEntry& e) { return rank(e.status) <= 2; });
}

bool isFigurePath(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  return suffix == QStringLiteral("png") || suffix == QStringLiteral("pdf");
}

DirectoryPairing pairDirectories(const QString& reference, const QString& candidate, const QString& skip) {
  DirectoryPairing pairing;
  const QStringList inReference = QFileInfo(reference).isDir() ? filesUnder(reference, skip) : QStringList();
  const QStringList inNew = filesUnder(candidate, skip);
  const std::set<QString> a(inReference.begin(), inReference.end()), b(inNew.begin(), inNew.end());
  QStringList all = inReference;
  for (const QString& path : inNew)
    if (!a.count(path)) all << path;
  naturalSort(all);
  std::set<QString> sidecars;
  for (const QString& path : all)
    if (isFigurePath(path)) sidecars.insert(sidecarPath(path));
  for (const QString& path : all) {
    const bool inA = a.count(path) > 0, inB = b.count(path) > 0;
    const bool figure = isFigurePath(path);
    if (!figure && !sidecars.count(path)) {
      pairing.ignored << (inA && inB ? path : path + (inA ? QStringLiteral(" (REF only)") : QStringLiteral(" (NEW only)")));
      continue;
    }
    if (!inB) pairing.missing << path;
    if (!inA) pairing.extra << path;
    if (figure) pairing.figures.push_back({path, joined(reference, path), joined(candidate, path), inA, inB});
  }
  return pairing;
}

ComparisonSummary compareInputs(const QString& reference, const QString& candidate, const CompareOptions& options,
                                const QString& skip, bool referenceMayBeMissing) {
  const InputKind newKind = inputKind(candidate);
  const bool referenceExists = QFileInfo::exists(reference);
  const InputKind referenceKind = !referenceExists && referenceMayBeMissing ? newKind : inputKind(reference);
  if (referenceKind != newKind)
    badInput(QStringLiteral("compare: expected two PNG files, two PDF files or two directories, got %1 and %2")
                 .arg(kindPhrase(referenceKind, reference), kindPhrase(newKind, candidate)));

  ComparisonSummary summary;
  summary.reference = reference;
  summary.candidate = candidate;
  summary.tolerance = options.tolerance;
  summary.dataTolerance = options.dataTolerance;
  summary.directories = newKind == InputKind::directory;
  std::vector<FigurePair> figures;
  if (summary.directories) {
    DirectoryPairing pairing = pairDirectories(reference, candidate, skip);
    summary.missingFiles = pairing.missing;
    summary.extraFiles = pairing.extra;
    summary.ignoredFiles = pairing.ignored;
    figures = std::move(pairing.figures);
  } else {
    const QString name = QFileInfo(candidate).fileName();
    figures.push_back({name, reference, candidate, referenceExists, true});
    if (!referenceExists) summary.extraFiles << name;
  }
  try {
    summary.entries = entriesOf(figures, options);
  } catch (const FigureFileError& error) {
    badInput(QString::fromUtf8(error.what()));
  }
  std::stable_sort(summary.entries.begin(), summary.entries.end(),
                   [](const SummaryEntry& x, const SummaryEntry& y) { return rank(x.status) < rank(y.status); });
  return summary;
}

}  // namespace koopinv::reports
