// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/comparison_text.h"

#include <QJsonArray>
#include <QRect>
#include <QSize>

#include "common/json_text.h"
#include "common/shortest_text.h"
#include "reports/compare/comparison_folder.h"

namespace koopinv::reports {
namespace {

QJsonArray sizeJson(QSize size) { return QJsonArray{size.width(), size.height()}; }

QString changeName(SeriesDifference::Change change) {
  switch (change) {
    case SeriesDifference::Change::values: return QStringLiteral("values");
    case SeriesDifference::Change::count: return QStringLiteral("count");
    case SeriesDifference::Change::added: return QStringLiteral("added");
    case SeriesDifference::Change::removed: return QStringLiteral("removed");
  }
  return QString();
}

QJsonObject dataJson(const DataComparison& d) {
  QJsonArray differences;
  for (const SeriesDifference& s : d.differences) {
    QJsonObject o{{QStringLiteral("name"), s.name},
                  {QStringLiteral("change"), changeName(s.change)},
                  {QStringLiteral("reference_count"), s.change == SeriesDifference::Change::added ? QJsonValue() : QJsonValue(s.referenceCount)},
                  {QStringLiteral("new_count"), s.change == SeriesDifference::Change::removed ? QJsonValue() : QJsonValue(s.newCount)}};
    if (s.change == SeriesDifference::Change::values) {
      o[QStringLiteral("max_abs_difference")] = jsonNumber(s.maxAbsDifference);
      o[QStringLiteral("index")] = s.index;
      o[QStringLiteral("t")] = s.t ? QJsonValue(*s.t) : QJsonValue();
      o[QStringLiteral("reference_value")] = jsonNumber(s.referenceValue);
      o[QStringLiteral("new_value")] = jsonNumber(s.newValue);
      o[QStringLiteral("differing_values")] = s.differingValues;
    }
    differences.append(o);
  }
  QJsonArray notes;
  for (const SidecarNote& n : d.notes)
    notes.append(QJsonObject{{QStringLiteral("field"), n.field}, {QStringLiteral("reference"), n.reference}, {QStringLiteral("new"), n.candidate}});
  return QJsonObject{{QStringLiteral("verdict"), dataVerdictName(d.verdict)},
                     {QStringLiteral("data_tolerance"), d.dataTolerance},
                     {QStringLiteral("series_compared"), static_cast<qint64>(d.seriesCompared)},
                     {QStringLiteral("max_abs_difference"), jsonNumber(d.maxAbsDifference)},
                     {QStringLiteral("differences"), differences},
                     {QStringLiteral("notes"), notes}};
}

QString entryText(const SummaryEntry& e, const QString& out) {
  QString text = QStringLiteral("%1  %2\n").arg(statusName(e.status), -16).arg(e.path);
  if (!e.comparison) return text;
  const FigureComparison& c = *e.comparison;
  if (e.status == SummaryEntry::Status::identical) return text;
  for (const QString& line : describeComparison(c)) text += QStringLiteral("    ") + line + QLatin1Char('\n');
  if (c.differs) text += QStringLiteral("    why it differs: %1\n").arg(c.problems.join(QStringLiteral("; ")));
  for (const PageComparison& page : c.pages)
    if (!page.diffPng.isEmpty()) text += QStringLiteral("    diff image: %1\n").arg(diffImagePath(out, e.path, c, page.page));
  return text;
}

}  // namespace

QString headerText(const ComparisonSummary& summary) {
  return QStringLiteral("comparing %1 (new) with %2 (reference): RMS tolerance %3, data tolerance %4\n")
      .arg(summary.candidate, summary.reference, shortestText(summary.tolerance), shortestText(summary.dataTolerance));
}

QString countsLine(const ComparisonSummary& summary) {
  int differing = 0, identical = 0, within = 0;
  for (const SummaryEntry& e : summary.entries) {
    differing += e.status == SummaryEntry::Status::differs;
    identical += e.status == SummaryEntry::Status::identical;
    within += e.status == SummaryEntry::Status::withinTolerance;
  }
  QStringList counts{QStringLiteral("%1 of %2 figure(s) differ").arg(differing).arg(summary.entries.size())};
  if (!summary.missingFiles.isEmpty()) counts << QStringLiteral("%1 file(s) missing in NEW").arg(summary.missingFiles.size());
  if (!summary.extraFiles.isEmpty()) counts << QStringLiteral("%1 extra in NEW").arg(summary.extraFiles.size());
  counts << QStringLiteral("%1 within tolerance").arg(within) << QStringLiteral("%1 identical").arg(identical);
  if (!summary.ignoredFiles.isEmpty()) counts << QStringLiteral("%1 file(s) ignored").arg(summary.ignoredFiles.size());
  return counts.join(QStringLiteral(", ")) + QLatin1Char('\n');
}

QJsonObject summaryJson(const ComparisonSummary& summary) {
  return QJsonObject{{QStringLiteral("reference"), summary.reference},
                     {QStringLiteral("new"), summary.candidate},
                     {QStringLiteral("tolerance"), summary.tolerance},
                     {QStringLiteral("data_tolerance"), summary.dataTolerance},
                     {QStringLiteral("differs"), anyDifference(summary)},
                     {QStringLiteral("missing"), QJsonArray::fromStringList(summary.missingFiles)},
                     {QStringLiteral("extra"), QJsonArray::fromStringList(summary.extraFiles)},
                     {QStringLiteral("ignored"), QJsonArray::fromStringList(summary.ignoredFiles)}};
}

QJsonObject entryJson(const SummaryEntry& e, const QString& diffFolder) {
  QJsonObject o{{QStringLiteral("path"), e.path}, {QStringLiteral("status"), statusName(e.status)}};
  if (!e.comparison) return o;
  const FigureComparison& c = *e.comparison;
  o[QStringLiteral("kind")] = c.kind == FigureKind::png ? QStringLiteral("png") : QStringLiteral("pdf");
  o[QStringLiteral("reference")] = c.reference;
  o[QStringLiteral("new")] = c.candidate;
  o[QStringLiteral("problems")] = QJsonArray::fromStringList(c.problems);
  o[QStringLiteral("reference_pages")] = c.referencePages;
  o[QStringLiteral("new_pages")] = c.newPages;
  QJsonArray pages;
  for (const PageComparison& page : c.pages) {
    const PixelComparison& p = page.pixels;
    const QRect& r = p.changedRegion;
    const bool written = !diffFolder.isEmpty() && !page.diffPng.isEmpty();
    pages.append(QJsonObject{
        {QStringLiteral("page"), page.page},
        {QStringLiteral("reference_size"), sizeJson(p.referenceSize)},
        {QStringLiteral("new_size"), sizeJson(p.newSize)},
        {QStringLiteral("rms"), p.sameSize ? QJsonValue(p.rms) : QJsonValue()},
        {QStringLiteral("max_difference"), p.sameSize ? QJsonValue(p.maxDifference) : QJsonValue()},
        {QStringLiteral("differing_pixels"), p.sameSize ? QJsonValue(p.differingPixels) : QJsonValue()},
        {QStringLiteral("differing_fraction"), p.sameSize ? QJsonValue(p.differingFraction) : QJsonValue()},
        {QStringLiteral("changed_region"), r.isEmpty() ? QJsonValue() : QJsonValue(QJsonArray{r.x(), r.y(), r.width(), r.height()})},
        {QStringLiteral("within_tolerance"), page.withinTolerance},
        {QStringLiteral("diff_image"), written ? QJsonValue(diffImagePath(diffFolder, e.path, c, page.page)) : QJsonValue()}});
  }
  o[QStringLiteral("pages")] = pages;
  o[QStringLiteral("reference_sidecar")] = c.referenceSidecar.isEmpty() ? QJsonValue() : QJsonValue(c.referenceSidecar);
  o[QStringLiteral("new_sidecar")] = c.newSidecar.isEmpty() ? QJsonValue() : QJsonValue(c.newSidecar);
  o[QStringLiteral("data")] = c.data ? QJsonValue(dataJson(*c.data)) : QJsonValue();
  return o;
}

QString comparisonText(const ComparisonSummary& summary, const QString& out, const QString& index) {
  QString text = headerText(summary);
  for (const SummaryEntry& e : summary.entries) text += entryText(e, out);
  // The figures missing or extra are listed above; their sidecars (and sidecars alone) here.
  const auto sidecarsOf = [](const QStringList& files) {
    QStringList sidecars;
    for (const QString& f : files)
      if (!isFigurePath(f)) sidecars << f;
    return sidecars;
  };
  if (const QStringList m = sidecarsOf(summary.missingFiles); !m.isEmpty())
    text += QStringLiteral("sidecars missing in NEW: %1\n").arg(m.join(QStringLiteral(", ")));
  if (const QStringList e = sidecarsOf(summary.extraFiles); !e.isEmpty())
    text += QStringLiteral("sidecars extra in NEW: %1\n").arg(e.join(QStringLiteral(", ")));
  if (!summary.ignoredFiles.isEmpty()) text += QStringLiteral("ignored: %1\n").arg(summary.ignoredFiles.join(QStringLiteral(", ")));
  text += countsLine(summary);
  text += QStringLiteral("summary page: %1\n").arg(index);
  return text;
}

QJsonObject comparisonJson(const ComparisonSummary& summary, const QString& out, const QString& index) {
  QJsonObject document = summaryJson(summary);
  QJsonArray figures;
  for (const SummaryEntry& e : summary.entries) figures.append(entryJson(e, out));
  document[QStringLiteral("figures")] = figures;
  document[QStringLiteral("summary")] = index;
  return document;
}

}  // namespace koopinv::reports
