// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/figure_comparison.h"

#include <algorithm>
#include <exception>
#include <memory>

#include <QFileInfo>
#include <QImage>
#include <QSize>

#include "common/shortest_text.h"
#include "core/work_pool.h"
#include "reports/base/figure_export.h"
#include "reports/base/sidecar.h"

namespace koopinv::reports {
namespace {

constexpr int kThumbnailWidth = 480;

QByteArray thumbnail(const QImage& image) {
  return encodePng(image.width() > kThumbnailWidth ? image.scaledToWidth(kThumbnailWidth, Qt::SmoothTransformation) : image);
}

QString sizeText(QSize size) { return QStringLiteral("%1 x %2").arg(size.width()).arg(size.height()); }

}  // namespace

QString rmsText(double rms, double tolerance) {
  const QString text = QString::number(rms, 'g', 4);
  return (rms > tolerance) != (text.toDouble() > tolerance) ? shortestText(rms) : text;
}

namespace {

/// The sidecars of a figure pair compared, or why they cannot be; read (through `cache` when
/// there is one) before the pages are, the failure kept until the pages are compared.
struct SidecarOutcome {
  QString referenceSidecar, newSidecar;
  std::optional<DataComparison> data;
  QString problem;
  std::exception_ptr error;
};

SidecarOutcome sidecarsOf(const QString& reference, const QString& candidate, double dataTolerance, SidecarCache* cache) {
  SidecarOutcome outcome;
  const auto read = [&](const QString& path) {
    return cache ? cache->read(path) : std::make_shared<const CheckedSidecar>(readSidecar(path), path);
  };
  try {
    const QString sideA = sidecarPath(reference), sideB = sidecarPath(candidate);
    const bool hasA = QFileInfo(sideA).isFile(), hasB = QFileInfo(sideB).isFile();
    if (hasA) outcome.referenceSidecar = sideA;
    if (hasB) outcome.newSidecar = sideB;
    if (hasA && hasB) {
      // The new sidecar is read first: of two that cannot be read, its problem is the one told.
      const std::shared_ptr<const CheckedSidecar> b = read(sideB);
      const std::shared_ptr<const CheckedSidecar> a = read(sideA);
      outcome.data = compareSidecars(*a, *b, dataTolerance);
      if (outcome.data->verdict == DataVerdict::differs) outcome.problem = QStringLiteral("data differs");
    } else if (hasA) {
      read(sideA);
      outcome.problem = QStringLiteral("no sidecar beside the new figure (the reference has %1)").arg(sideA);
    } else if (hasB) {
      read(sideB);
      outcome.problem = QStringLiteral("no sidecar beside the reference (the new figure has %1)").arg(sideB);
    }
  } catch (...) {
    outcome.error = std::current_exception();
  }
  return outcome;
}

/// Page `index` of two figure files compared; `same`: they draw the same pages (sameDrawing),
/// so the reference's page stands for both; `keepThumbnail`: a page found identical keeps one.
/// `separate`: the page is drawn from documents of its own, as on a thread of a pool.
PageComparison comparedPage(const FigureFile& a, const FigureFile& b, int index, bool same, bool keepThumbnail,
                            const CompareOptions& options, bool separate) {
  PageComparison page;
  page.page = index + 1;
  if (same) {
    // Files that draw the same pages (sameDrawing) have the same pixels: two PNG files of the
    // same bytes (their chunks and CRCs checked on opening), or two PDFs that differ in their
    // creation date. Only a thumbnail is drawn: the PNG file itself, or the PDF page
    // rasterised at the thumbnail's width.
    page.pixels.referenceSize = page.pixels.newSize = b.pageSize(index);
    page.pixels.sameSize = true;
    page.withinTolerance = page.pixels.rms <= options.tolerance;
    if (options.keepImages && keepThumbnail) {
      if (b.kind() == FigureKind::png) {
        page.images.thumbnail = b.bytes();
      } else {
        const int width = page.pixels.newSize.width();
        const double dpi = width > kThumbnailWidth ? kPdfDpi * kThumbnailWidth / width : kPdfDpi;
        page.images.thumbnail = encodePng(b.pdfPageAt(index, dpi, separate));
      }
    }
    return page;
  }
  const QImage x = separate ? a.separatePage(index) : a.page(index);
  const QImage y = separate ? b.separatePage(index) : b.page(index);
  page.pixels = comparePixels(x, y);
  page.withinTolerance = page.pixels.sameSize && page.pixels.rms <= options.tolerance;
  const bool identical = page.pixels.sameSize && page.pixels.differingPixels == 0;
  if (page.pixels.sameSize && !identical) page.diffPng = encodePng(differenceImage(x, y, page.pixels));
  if (options.keepImages) {
    if (identical) {
      if (keepThumbnail) page.images.thumbnail = thumbnail(y);
    } else {
      page.images.reference = a.kind() == FigureKind::png ? a.bytes() : encodePng(x);
      page.images.candidate = b.kind() == FigureKind::png ? b.bytes() : encodePng(y);
      page.images.diff = page.diffPng;
    }
  }
  return page;
}

}  // namespace

FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options) {
  return compareFigureFiles(reference, candidate, options, nullptr, nullptr);
}

FigureComparison compareFigureFiles(const QString& reference, const QString& candidate, const CompareOptions& options, WorkPool* pool,
                                    SidecarCache* sidecars) {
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

  // The sidecars first (their failure told after the pages', as when read last): when the files
  // draw the same pages, the data alone decides whether the summary page shows every page or
  // only the first (summary_page.h), and so which thumbnails are made.
  const SidecarOutcome side = sidecarsOf(reference, candidate, options.dataTolerance, sidecars);
  const bool same = sameDrawing(a, b);
  const bool shownWhole =
      !same || side.error || !side.problem.isEmpty() || (side.data && side.data->verdict != DataVerdict::identical);

  // Of two files that draw the same pages and are shown by their first page alone, a later page
  // of the first one's size in points is identical, and of its size in pixels, undrawn.
  const std::size_t common = static_cast<std::size_t>(std::min(result.referencePages, result.newPages));
  std::vector<char> drawn(common, 1);
  if (same && !shownWhole && a.kind() == FigureKind::pdf) {
    const QSizeF first = a.pagePoints(0);
    for (std::size_t i = 1; i < common; ++i) {
      const QSizeF size = a.pagePoints(static_cast<int>(i));
      drawn[i] = !(first.isValid() && size.width() == first.width() && size.height() == first.height());
    }
  }
  // Every other page on its own; the failure of the first page that fails is the one thrown.
  std::vector<PageComparison> pages(common);
  const bool separate = pool && pool->threads() > 1 && std::count(drawn.begin(), drawn.end(), 1) > 1;
  forEachInOrder(separate ? pool : nullptr, common, [&](std::size_t i) {
    if (drawn[i]) pages[i] = comparedPage(a, b, static_cast<int>(i), same, i == 0 || shownWhole, options, separate);
  });
  for (std::size_t i = 0; i < common; ++i) {
    if (drawn[i]) continue;
    pages[i].page = static_cast<int>(i) + 1;
    pages[i].pixels.referenceSize = pages[i].pixels.newSize = pages.front().pixels.newSize;
    pages[i].pixels.sameSize = true;
    pages[i].withinTolerance = pages[i].pixels.rms <= options.tolerance;
  }
  for (PageComparison& page : pages) {
    const QString where = paged ? QStringLiteral("page %1: ").arg(page.page) : QString();
    if (!page.pixels.sameSize) {
      result.problems << where + QStringLiteral("size %1 -> %2").arg(sizeText(page.pixels.referenceSize), sizeText(page.pixels.newSize));
    } else if (!page.withinTolerance) {
      result.problems << where + QStringLiteral("RMS %1 > %2").arg(rmsText(page.pixels.rms, options.tolerance), shortestText(options.tolerance));
    }
    result.pixelsIdentical = result.pixelsIdentical && page.pixels.sameSize && page.pixels.differingPixels == 0;
    result.pixelsWithinTolerance = result.pixelsWithinTolerance && page.withinTolerance;
    result.pages.push_back(std::move(page));
  }

  if (side.error) std::rethrow_exception(side.error);
  result.referenceSidecar = side.referenceSidecar;
  result.newSidecar = side.newSidecar;
  result.data = side.data;
  if (!side.problem.isEmpty()) result.problems << side.problem;
  result.differs = !result.problems.isEmpty();
  return result;
}

QStringList textFieldsAlone(const std::vector<SidecarNote>& notes) {
  // The fields whose words a figure draws (its title names the study, run and seed; the caption
  // is the report's), as against those that name the software that drew it.
  static const QStringList text{QStringLiteral("caption"), QStringLiteral("runs"), QStringLiteral("report"), QStringLiteral("figure")};
  QStringList fields;
  for (const SidecarNote& n : notes) {
    if (!text.contains(n.field)) return {};
    fields << n.field;
  }
  return fields;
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
    if (const QStringList text = textFieldsAlone(d.notes); !text.isEmpty()) {
      lines << QStringLiteral("only text changed (the title or caption: the sidecars differ in %1 alone, the software is the same): "
                              "the plotted numbers are the same")
                   .arg(text.join(QStringLiteral(", ")));
    } else {
      lines << (d.notes.empty()
                    ? QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (the sidecars name the "
                                     "same software: another machine's fonts or FreeType?)")
                    : QStringLiteral("the plotted numbers are the same: the pixels changed in the rendering alone (see the notes)"));
    }
  }
  for (const SidecarNote& n : d.notes) lines << QStringLiteral("note: %1: %2 -> %3").arg(n.field, n.reference, n.candidate);
  return lines;
}

}  // namespace koopinv::reports
