// SPDX-License-Identifier: GPL-3.0-or-later
#include "reports/render_module.h"

#include <QApplication>

#include "common/version.h"
#include "reports/compare/figure_compare.h"
#include "reports/quick_plot.h"
#include "reports/report.h"

namespace koopinv::reports {
namespace {

QCoreApplication* createApplication(int& argc, char** argv) { return new QApplication(argc, argv); }

bool compare(const CompareRequest& request, const ComparePrinter& print) {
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

const RenderModule kModule{kRenderModuleAbi, &codeVersion, &createApplication, &renderReport, &compare, &quickPlotBytes};

}  // namespace
}  // namespace koopinv::reports

extern "C" __attribute__((visibility("default"))) const koopinv::reports::RenderModule* koopinv_render_module() {
  return &koopinv::reports::kModule;
}
