// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/compare/summary_page.h"

#include <algorithm>
#include <map>

#include <QColor>

#include "common/shortest_text.h"

namespace koopinv::reports {
namespace {

QString statusClass(SummaryEntry::Status status) {
  switch (status) {
    case SummaryEntry::Status::differs: return QStringLiteral("differs");
    case SummaryEntry::Status::withinTolerance: return QStringLiteral("within");
    case SummaryEntry::Status::identical: return QStringLiteral("identical");
    case SummaryEntry::Status::missingInNew:
    case SummaryEntry::Status::extraInNew: return QStringLiteral("missing");
  }
  return QString();
}

QString escaped(const QString& text) { return text.toHtmlEscaped(); }

QString dataUri(const QByteArray& png) {
  return QStringLiteral("data:image/png;base64,") + QString::fromLatin1(png.toBase64());
}

QString imageFigure(const QString& caption, const QByteArray& png, const QString& alt) {
  if (png.isEmpty())
    return QStringLiteral("<figure><figcaption>%1</figcaption><div class=\"noimage\">no image</div></figure>").arg(caption);
  return QStringLiteral("<figure><figcaption>%1</figcaption><img src=\"%2\" alt=\"%3\"></figure>")
      .arg(caption, dataUri(png), escaped(alt));
}

const char* const kStyle = R"css(
:root { --differs: #c62828; --within: #b26a00; --identical: #2e7d32; --missing: #6a1b9a; }
* { box-sizing: border-box; }
body { margin: 0; background: #eef0f3; color: #1d232a; font: 14px/1.45 "DejaVu Sans", Verdana, Arial, sans-serif; }
header { background: #1f2933; color: #fff; padding: 16px 28px 14px; }
header h1 { margin: 0 0 6px; font-size: 22px; }
header p { margin: 3px 0; }
header code { background: rgba(255,255,255,0.14); padding: 1px 6px; border-radius: 3px; }
.overall { font-size: 17px; font-weight: bold; margin-top: 8px; }
.overall.differs { color: #ff8a80; } .overall.ok { color: #a5d6a7; }
.legend { font-size: 12.5px; color: #cfd8dc; }
.swatch { display: inline-block; width: 12px; height: 12px; vertical-align: -1px; margin: 0 4px 0 10px; border: 1px solid #fff; }
main { padding: 14px 28px 28px; }
h2 { font-size: 17px; margin: 22px 0 8px; }
table.toc { border-collapse: collapse; width: 100%; background: #fff; font-size: 13px; box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
table.toc th { text-align: left; background: #f6f7f9; font-weight: bold; }
table.toc th, table.toc td { padding: 4px 10px; border-bottom: 1px solid #e4e6ea; }
table.toc td.number { text-align: right; font-variant-numeric: tabular-nums; }
a { color: #0051e0; text-decoration: none; } a:hover { text-decoration: underline; }
.badge { display: inline-block; padding: 1px 9px; border-radius: 10px; color: #fff; font-size: 12px; font-weight: bold; white-space: nowrap; }
.badge.differs { background: var(--differs); } .badge.within { background: var(--within); }
.badge.identical { background: var(--identical); } .badge.missing { background: var(--missing); }
section.pair { background: #fff; margin: 16px 0; padding: 10px 16px 16px; border-left: 6px solid #999; box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
section.pair.differs { border-left-color: var(--differs); } section.pair.within { border-left-color: var(--within); }
section.pair.missing { border-left-color: var(--missing); } section.pair.identical { border-left-color: var(--identical); }
section.pair h3 { margin: 4px 0 6px; font-size: 16px; word-break: break-all; }
section.pair h3 .badge { margin-right: 8px; vertical-align: 2px; }
section.pair h4 { margin: 12px 0 4px; font-size: 14px; }
.paths { font-size: 12px; color: #5f6b76; word-break: break-all; margin: 0 0 6px; }
ul.lines { list-style: none; margin: 6px 0 10px; padding: 8px 10px; background: #f6f7f9; border-radius: 4px;
           font: 12.5px/1.5 "DejaVu Sans Mono", Menlo, Consolas, monospace; white-space: pre-wrap; word-break: break-word; }
ul.lines li.problem { color: var(--differs); font-weight: bold; }
.images { display: grid; grid-template-columns: repeat(3, minmax(0, 1fr)); gap: 12px; }
.images.one { grid-template-columns: minmax(0, 1fr) minmax(0, 2fr); }
figure { margin: 0; }
figcaption { font-size: 12px; color: #5f6b76; margin-bottom: 3px; }
figure img { display: block; width: 100%; height: auto; border: 1px solid #c9ced4; background: #fff; }
.noimage { border: 1px dashed #c9ced4; color: #8a949e; padding: 30px; text-align: center; font-size: 12px; }
input.zoom { display: none; }
label.zoomlabel { display: inline-block; margin: 0 0 6px; font-size: 12px; color: #0051e0; cursor: pointer; user-select: none; }
input.zoom:checked ~ .images { grid-template-columns: minmax(0, 1fr); }
.thumbs { display: grid; grid-template-columns: repeat(auto-fill, minmax(150px, 1fr)); gap: 8px; margin-top: 8px; }
.gallery { display: grid; grid-template-columns: repeat(auto-fill, minmax(300px, 1fr)); gap: 12px; align-items: start; }
.card { background: #fff; padding: 8px 10px 10px; border-top: 4px solid var(--identical); box-shadow: 0 1px 2px rgba(0,0,0,0.12); }
.card h3 { font-size: 13px; margin: 2px 0 4px; word-break: break-all; }
.card p { font-size: 12px; color: #5f6b76; margin: 0 0 6px; }
ul.files { background: #fff; margin: 0; padding: 8px 12px 8px 30px; font: 12.5px/1.6 "DejaVu Sans Mono", Menlo, Consolas, monospace; }
)css";

/// The largest RMS over the pages compared, as text for the table of contents.
QString rmsCell(const FigureComparison& c) {
  double rms = 0.0;
  for (const PageComparison& page : c.pages) {
    if (!page.pixels.sameSize) return QStringLiteral("size changed");
    rms = std::max(rms, page.pixels.rms);
  }
  return c.pages.empty() ? QStringLiteral("-") : rmsText(rms, c.tolerance);
}

QString pixelsCell(const FigureComparison& c) {
  qint64 differing = 0, all = 0;
  for (const PageComparison& page : c.pages) {
    differing += page.pixels.differingPixels;
    all += static_cast<qint64>(page.pixels.newSize.width()) * page.pixels.newSize.height();
  }
  if (all == 0) return QStringLiteral("-");
  return differing == 0 ? QStringLiteral("0") : QStringLiteral("%1%").arg(QString::number(100.0 * differing / all, 'g', 3));
}

QString dataCell(const FigureComparison& c) {
  if (c.data) return dataVerdictName(c.data->verdict);
  return c.referenceSidecar.isEmpty() && c.newSidecar.isEmpty() ? QStringLiteral("no sidecars") : QStringLiteral("sidecar missing");
}

QString linesList(const QStringList& lines, const QStringList& problems) {
  QString html = QStringLiteral("<ul class=\"lines\">");
  if (!problems.isEmpty())
    html += QStringLiteral("<li class=\"problem\">%1</li>").arg(escaped(QStringLiteral("differs: ") + problems.join(QStringLiteral("; "))));
  for (const QString& line : lines) html += QStringLiteral("<li>%1</li>").arg(escaped(line));
  return html + QStringLiteral("</ul>");
}

QString pairSection(const SummaryEntry& entry, int number) {
  const QString cls = statusClass(entry.status);
  QString html = QStringLiteral("<section class=\"pair %1\" id=\"figure-%2\"><h3><span class=\"badge %1\">%3</span>%4</h3>")
                     .arg(cls)
                     .arg(number)
                     .arg(escaped(statusName(entry.status)), escaped(entry.path));
  if (!entry.comparison) {
    const bool missing = entry.status == SummaryEntry::Status::missingInNew;
    html += QStringLiteral("<p class=\"paths\">only in %1: %2</p>")
                .arg(missing ? QStringLiteral("REF") : QStringLiteral("NEW"), escaped(entry.onlySidePath));
    html += linesList({}, {missing ? QStringLiteral("the reference has this figure, NEW does not")
                                   : QStringLiteral("NEW has this figure, the reference does not")});
    for (std::size_t i = 0; i < entry.onlySide.size(); ++i) {
      const QString caption = (missing ? QStringLiteral("reference") : QStringLiteral("new")) +
                              (entry.onlySide.size() > 1 ? QStringLiteral(", page %1").arg(i + 1) : QString());
      html += QStringLiteral("<div class=\"images one\">%1</div>").arg(imageFigure(caption, entry.onlySide[i], entry.path));
    }
    return html + QStringLiteral("</section>\n");
  }
  const FigureComparison& c = *entry.comparison;
  html += QStringLiteral("<p class=\"paths\">reference %1<br>new %2</p>").arg(escaped(c.reference), escaped(c.candidate));
  html += linesList(describeComparison(c), c.problems);
  const bool paged = c.pages.size() > 1;
  QString thumbs;
  for (const PageComparison& page : c.pages) {
    const QString suffix = paged ? QStringLiteral(", page %1").arg(page.page) : QString();
    if (!page.images.thumbnail.isEmpty()) {
      thumbs += imageFigure(QStringLiteral("page %1: identical").arg(page.page), page.images.thumbnail, entry.path + suffix);
      continue;
    }
    const QString id = QStringLiteral("zoom-%1-%2").arg(number).arg(page.page);
    if (paged)
      html += QStringLiteral("<h4>page %1 %2</h4>")
                  .arg(page.page)
                  .arg(page.withinTolerance ? QStringLiteral("(within tolerance)") : QStringLiteral("(differs)"));
    // The checkbox switches its own page between side by side and one image per row (CSS only).
    html += QStringLiteral("<div class=\"page\"><input type=\"checkbox\" class=\"zoom\" id=\"%1\"><label class=\"zoomlabel\" "
                           "for=\"%1\">one image per row / side by side</label>")
                .arg(id);
    html += QStringLiteral("<div class=\"images\">%1%2%3</div></div>")
                .arg(imageFigure(QStringLiteral("reference") + suffix, page.images.reference, QStringLiteral("reference ") + entry.path + suffix),
                     imageFigure(QStringLiteral("new") + suffix, page.images.candidate, QStringLiteral("new ") + entry.path + suffix),
                     page.pixels.sameSize ? imageFigure(QStringLiteral("difference (on the new image)") + suffix, page.images.diff,
                                                        QStringLiteral("difference ") + entry.path + suffix)
                                          : QStringLiteral("<figure><figcaption>difference</figcaption><div class=\"noimage\">"
                                                           "the sizes differ: no pixel comparison</div></figure>"));
  }
  if (!thumbs.isEmpty()) html += QStringLiteral("<div class=\"thumbs\">%1</div>").arg(thumbs);
  return html + QStringLiteral("</section>\n");
}

QString identicalCard(const SummaryEntry& entry, int number) {
  const FigureComparison& c = *entry.comparison;
  QString html = QStringLiteral("<div class=\"card\" id=\"figure-%1\"><h3>%2</h3><p>%3</p>")
                     .arg(number)
                     .arg(escaped(entry.path), escaped(describeComparison(c).join(QStringLiteral("; "))));
  if (!c.pages.empty() && !c.pages.front().images.thumbnail.isEmpty())
    html += QStringLiteral("<img src=\"%1\" alt=\"%2\" style=\"width:100%;border:1px solid #c9ced4\">")
                .arg(dataUri(c.pages.front().images.thumbnail), escaped(entry.path));
  return html + QStringLiteral("</div>\n");
}

QString fileList(const QString& title, const QStringList& files) {
  if (files.isEmpty()) return QString();
  QString html = QStringLiteral("<h2>%1 (%2)</h2><ul class=\"files\">").arg(escaped(title)).arg(files.size());
  for (const QString& f : files) html += QStringLiteral("<li>%1</li>").arg(escaped(f));
  return html + QStringLiteral("</ul>\n");
}

QString colour(QRgb rgb) { return QColor(rgb).name(); }

}  // namespace

QByteArray summaryHtml(const ComparisonSummary& summary) {
  std::map<SummaryEntry::Status, int> counts;
  for (const SummaryEntry& e : summary.entries) ++counts[e.status];
  const bool differs = anyDifference(summary);
  QStringList parts;
  parts << QStringLiteral("%1 of %2 figures differ").arg(counts[SummaryEntry::Status::differs]).arg(summary.entries.size());
  if (counts[SummaryEntry::Status::missingInNew]) parts << QStringLiteral("%1 missing in NEW").arg(counts[SummaryEntry::Status::missingInNew]);
  if (counts[SummaryEntry::Status::extraInNew]) parts << QStringLiteral("%1 extra in NEW").arg(counts[SummaryEntry::Status::extraInNew]);
  parts << QStringLiteral("%1 within tolerance").arg(counts[SummaryEntry::Status::withinTolerance]);
  parts << QStringLiteral("%1 identical").arg(counts[SummaryEntry::Status::identical]);

  QString html = QStringLiteral("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                                "<meta name=\"generator\" content=\"koopinv compare\">"
                                "<title>koopinv compare: %1 against %2</title><style>%3</style></head><body>\n")
                     .arg(escaped(summary.candidate), escaped(summary.reference), QString::fromLatin1(kStyle));
  html += QStringLiteral("<header><h1>koopinv compare</h1><p>reference <code>%1</code> &nbsp; new <code>%2</code></p>"
                         "<p>pixel tolerance: RMS &le; %3 (0-255, all channels) &nbsp; data tolerance: max |a - b| &le; %4</p>"
                         "<p class=\"overall %5\">%6</p>"
                         "<p class=\"legend\">difference images: the new figure in grey;"
                         "<span class=\"swatch\" style=\"background:%7\"></span>a channel changed by %8 or more of 255"
                         "<span class=\"swatch\" style=\"background:%9\"></span>less (edges, antialiasing)"
                         "<span class=\"swatch\" style=\"background:%10\"></span>frame around the changed region</p></header>\n<main>\n")
              .arg(escaped(summary.reference), escaped(summary.candidate), shortestText(summary.tolerance), shortestText(summary.dataTolerance),
                   differs ? QStringLiteral("differs") : QStringLiteral("ok"),
                   escaped(parts.join(QStringLiteral(" \u00b7 ")) + (differs ? QString() : QStringLiteral(": no differences"))),
                   colour(kDiffStrong), QString::number(kStrongDifference), colour(kDiffWeak), colour(kDiffFrame));

  html += QStringLiteral("<h2>Figures (%1)</h2><table class=\"toc\"><tr><th>figure</th><th>verdict</th><th>RMS</th>"
                         "<th>pixels differing</th><th>data</th></tr>\n")
              .arg(summary.entries.size());
  for (std::size_t i = 0; i < summary.entries.size(); ++i) {
    const SummaryEntry& e = summary.entries[i];
    const bool both = e.comparison.has_value();
    html += QStringLiteral("<tr><td><a href=\"#figure-%1\">%2</a></td><td><span class=\"badge %3\">%4</span></td>"
                           "<td class=\"number\">%5</td><td class=\"number\">%6</td><td>%7</td></tr>\n")
                .arg(i + 1)
                .arg(escaped(e.path), statusClass(e.status), escaped(statusName(e.status)),
                     both ? rmsCell(*e.comparison) : QStringLiteral("-"), both ? pixelsCell(*e.comparison) : QStringLiteral("-"),
                     both ? escaped(dataCell(*e.comparison)) : QStringLiteral("-"));
  }
  html += QStringLiteral("</table>\n");

  QString sections, gallery;
  for (std::size_t i = 0; i < summary.entries.size(); ++i) {
    const SummaryEntry& e = summary.entries[i];
    if (e.status == SummaryEntry::Status::identical && e.comparison && !e.comparison->differs) {
      gallery += identicalCard(e, static_cast<int>(i + 1));
    } else {
      sections += pairSection(e, static_cast<int>(i + 1));
    }
  }
  if (!sections.isEmpty()) html += QStringLiteral("<h2>To review</h2>\n") + sections;
  if (!gallery.isEmpty()) html += QStringLiteral("<h2>Identical</h2><div class=\"gallery\">\n") + gallery + QStringLiteral("</div>\n");
  html += fileList(QStringLiteral("Missing in NEW"), summary.missingFiles);
  html += fileList(QStringLiteral("Extra in NEW"), summary.extraFiles);
  html += fileList(QStringLiteral("Ignored (not .png, .pdf or a figure's .json sidecar)"), summary.ignoredFiles);
  html += QStringLiteral("</main></body></html>\n");
  return html.toUtf8();
}

}  // namespace koopinv::reports
