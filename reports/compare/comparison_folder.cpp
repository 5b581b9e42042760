// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/comparison_folder.h"

#include <algorithm>
#include <map>

#include <QByteArray>
#include <QDir>
#include <QFileInfo>

#include "common/errors.h"
#include "common/files.h"
#include "reports/compare/summary_page.h"

namespace koopinv::reports {

QString diffImagePath(const QString& out, const QString& path, const FigureComparison& comparison, int page) {
  const bool paged = std::max(comparison.referencePages, comparison.newPages) > 1;
  return QDir(out).filePath(paged ? QStringLiteral("%1-p%2-diff.png").arg(path).arg(page) : path + QStringLiteral("-diff.png"));
}

QString writeComparisonFolder(const ComparisonSummary& summary, const QString& out) {
  if (!QDir().mkpath(out) || !QFileInfo(out).isDir())
    throw InputError(QStringLiteral("--out"), QStringLiteral("cannot create the folder %1").arg(out));
  // The diff images to write: path -> PNG bytes.
  std::map<QString, QByteArray> images;
  for (const SummaryEntry& e : summary.entries) {
    if (!e.comparison) continue;
    for (const PageComparison& page : e.comparison->pages)
      if (!page.diffPng.isEmpty()) images[diffImagePath(out, e.path, *e.comparison, page.page)] = page.diffPng;
  }
  for (const auto& [path, bytes] : images) {
    const QString folder = QFileInfo(path).absolutePath();
    if (!QDir().mkpath(folder)) throw InputError(QString(), QStringLiteral("%1: cannot create the folder").arg(folder));
    writeFileAtomically(path, bytes);
  }
  const QString index = QDir(out).filePath(QStringLiteral("index.html"));
  writeFileAtomically(index, summaryHtml(summary));
  return index;
}

}  // namespace koopinv::reports
