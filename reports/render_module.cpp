// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/render_module.h"

#include <malloc.h>

#include <QApplication>

#include "common/version.h"
#include "reports/compare/figure_compare.h"
#include "reports/report.h"

namespace koopinv::reports {
namespace {

/// A drawing process allocates and frees blocks of megabytes, one or more an image: page
/// bitmaps, figure images, PNG data. glibc maps each block above its mmap threshold afresh and
/// unmaps it when freed, and grows and trims its heaps a little at a time, so the next image
/// is faulted in page by page again (perf: 10-15% of koopinv compare's time in the kernel's
/// page faults, with about 1,000 mprotect and brk calls). Blocks up to kKeptBlock are taken
/// from the heap instead, the heap grows by at least kHeapStep at a time, and freed memory is
/// kept for the next image rather than trimmed. Called before the first image is made.
void keepImageMemory() {
  constexpr int kKeptBlock = 32 << 20;  // the largest mmap threshold mallopt takes on 64-bit
  constexpr int kHeapStep = 64 << 20;
  mallopt(M_MMAP_THRESHOLD, kKeptBlock);
  mallopt(M_TRIM_THRESHOLD, 8 * kKeptBlock);
  mallopt(M_TOP_PAD, kHeapStep);
}

QCoreApplication* createApplication(int& argc, char** argv) {
  keepImageMemory();
  return new QApplication(argc, argv);
}

bool compare(const CompareRequest& request, const ComparePrinter& print) {
  keepImageMemory();
  CompareOptions options;
  options.tolerance = request.tolerance;
  options.dataTolerance = request.dataTolerance;
  options.keepImages = !request.update;
  // Everything is read and checked before anything is written. With --update a reference that
  // does not exist yet is created, and the output folder is not skipped (none is written).
  const ComparisonSummary summary = compareInputs(request.reference, request.candidate, options,
                                                  request.update ? QString() : request.outAbsolute, request.update);
  if (request.update) {
    const UpdatePlan plan = planUpdate(summary);
    // What is replaced is printed before it is.
    if (!request.json) print.text(plan.text);
    applyUpdate(plan);
    if (request.json) {
      print.json(updateJson(summary, plan));
    } else if (!plan.copies.empty()) {
      print.text(plan.done);
    }
    return false;
  }
  const QString index = writeComparisonFolder(summary, request.out);
  if (request.json) {
    print.json(comparisonJson(summary, request.out, index));
  } else {
    print.text(comparisonText(summary, request.out, index));
  }
  return anyDifference(summary);
}

const RenderModule kModule{kRenderModuleAbi, &codeVersion, &createApplication, &renderReport, &compare};

}  // namespace
}  // namespace koopinv::reports

extern "C" __attribute__((visibility("default"))) const koopinv::reports::RenderModule* koopinv_render_module() {
  return &koopinv::reports::kModule;
}
