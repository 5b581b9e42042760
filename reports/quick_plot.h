// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file quick_plot.h
/// `koopinv plot`: one figure of a stored entry's series against time, in the report's style
/// (base/style.h), written as PNG (the report's 1600 x 1000 pixels) or vector PDF (800 x 500
/// logical pixels), the bytes deterministic like every figure of a report.

#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <QByteArray>
#include <QDateTime>
#include <QString>

namespace koopinv::reports {

/// What `koopinv plot` draws. Plain value.
struct QuickPlot {
  QString title;                 ///< "<study> run <id>: <entry>"
  Eigen::RowVectorXd t;          ///< the grid times
  /// The curves, each over t: its name (the legend's), its values and whether it is an error
  /// (drawn in a panel of its own below the others, around zero).
  struct Curve {
    QString name;
    Eigen::RowVectorXd values;
    bool error = false;
  };
  std::vector<Curve> curves;
  double windowBegin = 0.0, windowEnd = 0.0;  ///< the evaluation window, shaded
  QDateTime created;             ///< the PDF's creation date (the run's)
};

enum class QuickPlotFormat { png, pdf };

/// The bytes of the figure's file.
QByteArray quickPlotBytes(const QuickPlot& plot, QuickPlotFormat format);

}  // namespace koopinv::reports
