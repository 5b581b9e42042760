// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/report.h"

#include <algorithm>
#include <stdexcept>

#include <QDir>
#include <QJsonDocument>

#include <qcustomplot.h>

#include "common/files.h"
#include "reports/base/figure_export.h"
#include "reports/figure_list.h"
#include "reports/report_pdf.h"
#include "reports/base/sidecar.h"
#include "reports/base/style.h"

namespace koopinv::reports {
namespace {

/// The sidecar of one figure of the report.
QJsonObject sidecarJson(const Report& report, const FigureJob& job) {
  Sidecar sidecar{job.stem, job.caption, report.name, {}, job.data, report.software, static_cast<bool>(job.image)};
  for (const ReportRun* run : job.runs) sidecar.runs.push_back({run->id, run->study, run->seed});
  return sidecarJson(sidecar);
}

}  // namespace

QStringList renderReport(const Report& report, const QString& directory, FigureFormats formats) {
  if (report.runs.empty()) throw std::invalid_argument("a report needs at least one run");
  registerFonts();
  if (!QDir().mkpath(directory)) throw std::runtime_error("cannot create the folder " + directory.toStdString());
  const QDir dir(directory);
  // The files carry the time of the newest run, so they depend on the stored runs alone.
  QDateTime created = report.runs.front().provenance.finished;
  for (const ReportRun& run : report.runs) created = std::max(created, run.provenance.finished);

  const std::vector<FigureJob> jobs = figureJobs(report);
  QStringList written;
  if (formats != FigureFormats::png) {
    QByteArray pdf = reportPdf(report, jobs);
    pinPdfCreationDate(pdf, created);
    writeFileAtomically(dir.filePath(QStringLiteral("report.pdf")), pdf);
    written << dir.filePath(QStringLiteral("report.pdf"));
  }
  const Style& s = style();
  for (const FigureJob& job : jobs) {
    const QString png = dir.filePath(job.stem + QStringLiteral(".png"));
    const QString pdf = dir.filePath(job.stem + QStringLiteral(".pdf"));
    const QString sidecar = dir.filePath(job.stem + QStringLiteral(".json"));
    writeFileAtomically(sidecar, QJsonDocument(sidecarJson(report, job)).toJson(QJsonDocument::Indented));
    written << sidecar;
    if (job.image) {
      const QImage image = job.image(s.pngSize);
      if (formats != FigureFormats::pdf) {
        saveImagePng(image, png);
        written << png;
      }
      if (formats != FigureFormats::png) {
        saveImagePdf(image, pdf, s.logicalSize, job.caption, created);
        written << pdf;
      }
      continue;
    }
    QCustomPlot plot;
    plot.resize(s.logicalSize);
    job.draw(plot);
    if (formats != FigureFormats::pdf) {
      savePng(plot, png, s.pngSize);
      written << png;
    }
    if (formats != FigureFormats::png) {
      savePdf(plot, pdf, s.logicalSize, job.caption, created);
      written << pdf;
    }
  }
  return written;
}

}  // namespace koopinv::reports
