// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file provenance.h
/// Where, when and with what a run was computed: what the database stores beside every run and
/// what its report prints in the reproducibility block. Plain value.

#include <QDateTime>
#include <QString>

namespace koopinv {

/// Where and with what a run was computed.
struct RunProvenance {
  QDateTime started, finished;  ///< UTC
  double wallSeconds = 0.0;
  double computeSeconds = 0.0;
  int threads = 1;
  QString command;  ///< the command line that made the run
  QString codeVersion;  ///< git describe of the build
  bool codeDirty = false;
  QString eigenVersion, qtVersion, sqliteVersion, compiler, host;
};

}  // namespace koopinv
