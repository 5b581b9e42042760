// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file render_module.h
/// The drawing module, libkoopinv-render.so: everything of reports/ that needs Qt Gui and
/// Widgets, QCustomPlot, OSMesa or poppler, behind one table of entry points. The koopinv binary
/// links none of those libraries; it loads the module the first time a command draws (a report
/// for `run` and `report`, figure regression for `compare`; app/report/render_module_loader.h),
/// so that every other command starts with Qt Core, SQLite and the C++ runtime alone.
///
/// The module is built from the same sources and by the same compiler as the binary, so the
/// table passes C++ values (the report model of base/report_model.h, Qt strings) as they are.
/// `abi` changes whenever the table or a type it passes changes; the loader refuses a module of
/// another abi (a binary and a module from different builds).

#include <functional>

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include "reports/base/report_model.h"
#include "reports/quick_plot.h"

class QCoreApplication;

namespace koopinv::reports {

/// What `koopinv compare` asks for, its options parsed and checked by the command line.
struct CompareRequest {
  QString reference, candidate;  ///< REF and NEW: two PNG files, two PDF files or two directories
  QString out;                   ///< the summary folder, as given
  QString outAbsolute;           ///< the same, absolute: skipped when walking REF and NEW
  double tolerance = 0.0;        ///< RMS on 0-255 pixel values
  double dataTolerance = 0.0;    ///< the largest |a - b| allowed in the sidecars' series
  bool update = false;           ///< replace the references that differ
  bool json = false;             ///< print JSON instead of text
};

/// Where `koopinv compare` prints, in the order it prints.
struct ComparePrinter {
  std::function<void(const QString&)> text;
  std::function<void(const QJsonObject&)> json;
};

inline constexpr int kRenderModuleAbi = 2;

struct RenderModule {
  int abi = kRenderModuleAbi;
  /// The code version the module was built from (common/version.h); the loader refuses a module
  /// of another version.
  QString (*codeVersion)() = nullptr;
  /// The application a drawing command runs in: a QApplication (QCustomPlot is a QWidget).
  QCoreApplication* (*createApplication)(int& argc, char** argv) = nullptr;
  /// reports::renderReport (report.h).
  QStringList (*renderReport)(const Report& report, const QString& directory, FigureFormats formats) = nullptr;
  /// `koopinv compare`: compares, writes the summary folder or applies --update, prints; returns
  /// whether something differs, is missing or extra. Throws InputError for unreadable input.
  bool (*compare)(const CompareRequest& request, const ComparePrinter& print) = nullptr;
  /// `koopinv plot`: the figure's file (reports/quick_plot.h).
  QByteArray (*plot)(const QuickPlot& plot, QuickPlotFormat format) = nullptr;
};

}  // namespace koopinv::reports

/// The module's one exported symbol.
extern "C" const koopinv::reports::RenderModule* koopinv_render_module();
inline constexpr const char* kRenderModuleSymbol = "koopinv_render_module";
inline constexpr const char* kRenderModuleFile = "libkoopinv-render.so";
