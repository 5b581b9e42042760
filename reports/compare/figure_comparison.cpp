// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/figure_comparison.h"

#include <algorithm>

#include <QFileInfo>
#include <QImage>
#include <QSize>

#include "common/shortest_text.h"
#include "reports/base/sidecar.h"

namespace koopinv::reports {
namespace {

constexpr int kThumbnailWidth = 480;

QByteArray thumbnail(const QImage& image) {
  return pngBytes(image.width() > kThumbnailWidth ? image.scaledToWidth(kThumbnailWidth, Qt::SmoothTransformation) : image);
}

QString sizeText(QSize size) { return QStringLiteral("%1 x %2").arg(size.width()).arg(size.height()); }

}  // namespace

QString rmsText(double rms, double tolerance) {
  const QString text = QString::number(rms, 'g', 4);
  return (rms > tolerance) != (text.toDouble() > tolerance) ? shortestText(rms) : text;
}

FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options) {
  const FigureFile a(reference);
  const FigureFile b(candidate);
  if (a.kind() != b.kind())
    throw FigureFileError(QStringLiteral("%1 and %2: expected two figures of one kind, got a %3 and a %4")
                              .arg(reference, candidate, figureKindName(a.kind()), figureKindName(b.kind()))
                              .toStdString());
  FigureComparison result;
  result.reference = reference;
  result.candidate = candidate;
  result.kind = a.kind();
  result.tolerance = options.tolerance;
  result.referencePages = a.pageCount();
  result.newPages = b.pageCount();
  result.pixelsIdentical = result.referencePages == result.newPages;
  result.pixelsWithinTolerance = result.referencePages == result.newPages;
  if (result.referencePages != result.newPages)
    result.problems << QStringLiteral("%1 pages -> %2 pages").arg(result.referencePages).arg(result.newPages);
  const bool paged = a.kind() == FigureKind::pdf && std::max(result.referencePages, result.newPages) > 1;
  for (int i = 0; i < std::min(result.referencePages, result.newPages); ++i) {
    const QImage x = a.page(i), y = b.page(i);
    PageComparison page;
    page.page = i + 1;
    page.pixels = comparePixels(x, y);
    page.withinTolerance = page.pixels.sameSize && page.pixels.rms <= options.tolerance;
    const QString where = paged ? QStringLiteral("page %1: ").arg(page.page) : QString();
    if (!page.pixels.sameSize) {
      result.problems << where + QStringLiteral("size %1 -> %2").arg(sizeText(page.pixels.referenceSize), sizeText(page.pixels.newSize));
    } else if (!page.withinTolerance) {
      result.problems << where + QStringLiteral("RMS %1 > %2").arg(rmsText(page.pixels.rms, options.tolerance), shortestText(options.tolerance));
    }
    const bool identical = page.pixels.sameSize && page.pixels.differingPixels == 0;
    if (page.pixels.sameSize && !identical) page.diffPng = pngBytes(differenceImage(x, y));
    if (options.keepImages) {
      if (identical) {
        page.images.thumbnail = thumbnail(y);
      } else {
        page.images.reference = a.kind() == FigureKind::png ? a.bytes() : pngBytes(x);
        page.images.candidate = b.kind() == FigureKind::png ? b.bytes() : pngBytes(y);
        page.images.diff = page.diffPng;
      }
    }
    result.pixelsIdentical = result.pixelsIdentical && identical;
    result.pixelsWithinTolerance = result.pixelsWithinTolerance && page.withinTolerance;
    result.pages.push_back(std::move(page));
  }

  const QString sideA = sidecarPath(reference), sideB = sidecarPath(candidate);
  const bool hasA = QFileInfo(sideA).isFile(), hasB = QFileInfo(sideB).isFile();
  if (hasA) result.referenceSidecar = sideA;
  if (hasB) result.newSidecar = sideB;
  if (hasA && hasB) {
    result.data = compareSidecars(readSidecar(sideA), readSidecar(sideB), options.dataTolerance);
    if (result.data->verdict == DataVerdict::differs) result.problems << QStringLiteral("data differs");
  } else if (hasA) {
    readSidecar(sideA);
    result.problems << QStringLiteral("no sidecar beside the new figure (the reference has %1)").arg(sideA);
  } else if (hasB) {
    readSidecar(sideB);
    result.problems << QStringLiteral("no sidecar beside the reference (the new figure has %1)").arg(sideB);
  }
  result.differs = !result.problems.isEmpty();
  return result;
}

QStringList describeComparison(const FigureComparison& c) {
  QStringList lines;
  const auto pixelLine = [&](const PageComparison& page) {
    const PixelComparison& p = page.pixels;
    if (!p.sameSize)
      return QStringLiteral("size %1 -> %2: not compared pixel by pixel").arg(sizeText(p.referenceSize), sizeText(p.newSize));
    if (p.differingPixels == 0) return QStringLiteral("pixels identical (%1)").arg(sizeText(p.newSize));
    const QRect& r = p.changedRegion;
    return QStringLiteral("RMS %1 %2 %3; max channel difference %4 of 255; %5 pixels differ (%6%), in x %7-%8, y %9-%10")
        .arg(rmsText(p.rms, c.tolerance), page.withinTolerance ? QStringLiteral("<=") : QStringLiteral(">"), shortestText(c.tolerance))
        .arg(p.maxDifference)
        .arg(p.differingPixels)
        .arg(QString::number(100.0 * p.differingFraction, 'g', 3))
        .arg(r.left())
        .arg(r.right())
        .arg(r.top())
        .arg(r.bottom());
  };
  if (c.referencePages != c.newPages)
    lines << QStringLiteral("%1 pages -> %2 pages; the first %3 compared").arg(c.referencePages).arg(c.newPages).arg(c.pages.size());
  const bool paged = c.kind == FigureKind::pdf && std::max(c.referencePages, c.newPages) > 1;
  if (!paged) {
    for (const PageComparison& page : c.pages) lines << pixelLine(page);
  } else {
    int identical = 0;
    for (const PageComparison& page : c.pages) {
      if (page.pixels.sameSize && page.pixels.differingPixels == 0) {
        ++identical;
      } else {
        lines << QStringLiteral("page %1: ").arg(page.page) + pixelLine(page);
      }
    }
    if (identical > 0)
      lines << (identical == static_cast<int>(c.pages.size()) ? QStringLiteral("all %1 pages pixel-identical").arg(identical)
                                                                : QStringLiteral("%1 other pages pixel-identical").arg(identical));
  }

  if (!c.data) {
    if (!c.referenceSidecar.isEmpty())
      lines << QStringLiteral("data not compared: no sidecar beside the new figure (the reference has %1)").arg(c.referenceSidecar);
    else if (!c.newSidecar.isEmpty())
      lines << QStringLiteral("data not compared: no sidecar beside the reference (the new figure has %1)").arg(c.newSidecar);
    else
      lines << QStringLiteral("data not compared: neither figure has a sidecar");
    return lines;
  }
  const DataComparison& d = *c.data;
  switch (d.verdict) {
    case DataVerdict::identical:
      lines << QStringLiteral("data identical (%1 series, every hash equal)").arg(d.seriesCompared);
      break;
    case DataVerdict::withinTolerance:
      lines << QStringLiteral("data within tolerance (%1 series, max |a - b| = %2 <= %3)")
                   .arg(d.seriesCompared)
                   .arg(shortestText(d.maxAbsDifference), shortestText(d.dataTolerance));
      break;
    case DataVerdict::differs:
      lines << QStringLiteral("data differs (%1 series compared, data tolerance %2):").arg(d.seriesCompared).arg(shortestText(d.dataTolerance));
      break;
  }
  for (const SeriesDifference& s : d.differences) {
    switch (s.change) {
      case SeriesDifference::Change::values:
        lines << QStringLiteral("  \"%1\": max |a - b| = %2 at index %3%4: %5 -> %6; %7 of %8 values differ")
                     .arg(s.name, shortestText(s.maxAbsDifference))
                     .arg(s.index)
                     .arg(s.t ? QStringLiteral(" (t = %1)").arg(shortestText(*s.t)) : QString())
                     .arg(shortestText(s.referenceValue), shortestText(s.newValue))
                     .arg(s.differingValues)
                     .arg(s.newCount);
        break;
      case SeriesDifference::Change::count:
        lines << QStringLiteral("  \"%1\": %2 values -> %3 values").arg(s.name).arg(s.referenceCount).arg(s.newCount);
        break;
      case SeriesDifference::Change::added:
        lines << QStringLiteral("  \"%1\": added (%2 values)").arg(s.name).arg(s.newCount);
        break;
      case SeriesDifference::Change::removed:
        lines << QStringLiteral("  \"%1\": removed (it had %2 values)").arg(s.name).arg(s.referenceCount);
        break;
    }
  }
  if (d.verdict != DataVerdict::differs && !c.pixelsIdentical) {
    lines << (d.notes.empty()
                  ? QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (the sidecars name the "
                                   "same software: another machine's fonts or FreeType?)")
                  : QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (see the notes)"));
  }
  for (const SidecarNote& n : d.notes) lines << QStringLiteral("note: %1: %2 -> %3").arg(n.field, n.reference, n.candidate);
  return lines;
}

}  // namespace koopinv::reports
