// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/report_pdf.h"

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include <QBuffer>
#include <QPdfWriter>
#include <QTextDocument>

#include <qcustomplot.h>

#include "reports/base/figure_export.h"
#include "reports/base/figure_views.h"
#include "reports/pages/pages.h"
#include "reports/base/style.h"

namespace koopinv::reports {
namespace {

using namespace pages;

QString bodyHtml(const Report& report) {
  QString html = titleSection(report);
  std::set<QString> studies;
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second) continue;
    html += plantSection(run) + settingsSection(run);
  }
  // The summaries of the studies beyond the paper's before the tables of every entry.
  studies.clear();
  for (const ReportRun& run : report.runs) {
    if (!studies.insert(run.study).second) continue;
    if (hasTestReferences(run)) html += methodsSection(run) + designsSection(run);
    if (const std::optional<RepetitionSweepView> sweep = repetitionSweepOf(studyCases(report, run.study)))
      html += repetitionSweepSection(*sweep);
  }
  return html + resultsSection(report);
}

/// The A4 page at 96 dpi, in pixels, and its margins.
constexpr double kPageWidth = 793.7, kPageHeight = 1122.5, kMargin = 56.0, kFooter = 28.0;

void footer(QPainter& painter, int page, int pages, const QString& name) {
  painter.save();
  painter.setFont(styleFont(8.0));
  painter.setPen(style().axis);
  const QRectF area(kMargin, kPageHeight - kMargin + 8.0, kPageWidth - 2 * kMargin, kFooter);
  painter.drawText(area, Qt::AlignLeft | Qt::AlignTop, QStringLiteral("koopinv report: %1").arg(name));
  painter.drawText(area, Qt::AlignRight | Qt::AlignTop, QStringLiteral("page %1 of %2").arg(page).arg(pages));
  painter.restore();
}

std::unique_ptr<QTextDocument> textDocument(const QString& html) {
  auto document = std::make_unique<QTextDocument>();
  document->setDefaultFont(styleFont(9.0));
  document->setDefaultStyleSheet(QStringLiteral("h1 { font-size: 20pt; } h2 { font-size: 14pt; } h3 { font-size: 11pt; } "
                                                "th { background-color: #eeeeee; } pre, tt { font-family: '%1'; font-size: 8pt; }")
                                     .arg(style().monoFamily));
  document->setDocumentMargin(0);
  document->setPageSize(QSizeF(kPageWidth - 2 * kMargin, kPageHeight - 2 * kMargin));
  document->setHtml(html);
  return document;
}

}  // namespace

QByteArray reportPdf(const Report& report, const std::vector<FigureJob>& jobs, const FigurePainter& paint) {
  const std::unique_ptr<QTextDocument> body = textDocument(bodyHtml(report));
  const std::unique_ptr<QTextDocument> closing = textDocument(reproducibilitySection(report));
  const int figurePages = static_cast<int>((jobs.size() + 1) / 2);
  const int pages = body->pageCount() + figurePages + closing->pageCount();

  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QPdfWriter writer(&buffer);
  configurePdfWriter(writer, QStringLiteral("koopinv report: %1").arg(report.name));
  writer.setPageSize(QPageSize(QPageSize::A4));
  QCPPainter painter;
  if (!painter.begin(&writer)) throw std::runtime_error("cannot start report.pdf");
  painter.setMode(QCPPainter::pmVectorized);
  painter.setMode(QCPPainter::pmNoCaching);
  int page = 0;
  const auto newPage = [&] {
    if (page > 0) writer.newPage();
    ++page;
  };
  const auto drawText = [&](QTextDocument& document) {
    const double height = kPageHeight - 2 * kMargin;
    for (int p = 0; p < document.pageCount(); ++p) {
      newPage();
      painter.save();
      painter.translate(kMargin, kMargin - p * height);
      document.drawContents(&painter, QRectF(0, p * height, kPageWidth - 2 * kMargin, height));
      painter.restore();
      footer(painter, page, pages, report.name);
    }
  };
  drawText(*body);
  const Style& s = style();
  const double width = kPageWidth - 2 * kMargin;
  const double figureHeight = s.logicalSize.height() * width / s.logicalSize.width();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const bool top = i % 2 == 0;
    if (top) newPage();
    const double y = kMargin + (top ? 0.0 : figureHeight + 70.0);
    paint(i, painter, QRectF(kMargin, y, width, figureHeight));
    painter.save();
    painter.setFont(styleFont(8.5));
    painter.setPen(s.axis);
    painter.drawText(QRectF(kMargin, y + figureHeight + 6.0, width, 56.0), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
                     QStringLiteral("%1 (%2). %3").arg(jobs[i].stem, QStringLiteral("figure %1").arg(i + 1), jobs[i].caption));
    painter.restore();
    if (!top || i + 1 == jobs.size()) footer(painter, page, pages, report.name);
  }
  drawText(*closing);
  painter.end();
  return bytes;
}

}  // namespace koopinv::reports
