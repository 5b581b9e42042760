// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/report.h"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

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

/// Runs tasks one at a time on a thread of its own, in the order they are posted: a figure's
/// PNG is encoded and its sidecar made while the GUI thread draws the next figure (QCustomPlot
/// draws on the GUI thread only). post() waits for the task before, so one task runs at a time
/// and at most two figures' images are held. The files' bytes do not depend on which thread
/// made them. A task's exception is rethrown by the next post() or by finish().
class FileThread {
 public:
  FileThread() : thread_([this] { work(); }) {}
  FileThread(const FileThread&) = delete;
  FileThread& operator=(const FileThread&) = delete;
  ~FileThread() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  void post(std::function<void()> task) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !task_; });
    rethrow();
    task_ = std::move(task);
    changed_.notify_all();
  }

  /// Waits for the last task; rethrows the failure of a task.
  void finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !task_; });
    rethrow();
  }

 private:
  void rethrow() {
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      changed_.wait(lock, [this] { return task_ || stopping_; });
      if (!task_) return;
      lock.unlock();
      std::exception_ptr failure;
      try {
        task_();
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      if (failure && !failure_) failure_ = failure;
      task_ = nullptr;
      changed_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> task_;  ///< the task waiting or running
  std::exception_ptr failure_;
  bool stopping_ = false;
  std::thread thread_;  ///< last: it starts once the members it uses exist
};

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
  const Style& s = style();
  const bool png = formats != FigureFormats::pdf, pdf = formats != FigureFormats::png;
  QStringList figureFiles;
  // Figure i is drawn into images[i % 2] while the file thread encodes figure i - 1 from the
  // other (post() waited for figure i - 2).
  std::array<QImage, 2> images;
  FileThread files;
  // Each figure is drawn once, for its PNG (raster), its PDF and its place in report.pdf
  // (vectors); `page` is null when there is no report.pdf.
  const auto drawFigure = [&](std::size_t i, QCPPainter* page, const QRectF& box) {
    const FigureJob& job = jobs[i];
    const QString stem = dir.filePath(job.stem);
    const QString pngPath = stem + QStringLiteral(".png"), pdfPath = stem + QStringLiteral(".pdf"),
                  sidecarPath = stem + QStringLiteral(".json");
    figureFiles << sidecarPath;
    if (png) figureFiles << pngPath;
    if (pdf) figureFiles << pdfPath;
    QImage& raster = images[i % 2];
    QByteArray figurePdf;
    if (job.image) {
      raster = job.image(s.pngSize);
      if (pdf) figurePdf = imagePdf(raster, s.logicalSize, job.caption, created);
      if (page) page->drawImage(box, raster);
    } else {
      QCustomPlot plot;
      plot.resize(s.logicalSize);
      job.draw(plot);
      if (png) rasterFigure(plot, raster, s.pngSize);
      if (pdf) figurePdf = plotPdf(plot, s.logicalSize, job.caption, created);
      if (page) paintFigure(plot, *page, box, s.logicalSize);
    }
    // The files are written on the file thread too (QSaveFile syncs each to disk on commit).
    files.post([&report, &job, image = png ? &raster : nullptr, figurePdf, pngPath, pdfPath, sidecarPath] {
      writeFileAtomically(sidecarPath, QJsonDocument(sidecarJson(report, job)).toJson(QJsonDocument::Indented));
      if (image) saveImagePng(*image, pngPath);
      if (!figurePdf.isEmpty()) writeFileAtomically(pdfPath, figurePdf);
    });
  };

  QStringList written;
  if (pdf) {
    QByteArray bytes = reportPdf(report, jobs, [&](std::size_t i, QCPPainter& page, const QRectF& box) { drawFigure(i, &page, box); });
    pinPdfCreationDate(bytes, created);
    writeFileAtomically(dir.filePath(QStringLiteral("report.pdf")), bytes);
    written << dir.filePath(QStringLiteral("report.pdf"));
  } else {
    for (std::size_t i = 0; i < jobs.size(); ++i) drawFigure(i, nullptr, QRectF());
  }
  files.finish();
  return written + figureFiles;
}

}  // namespace koopinv::reports
