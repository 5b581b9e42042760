// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The exit codes of every koopinv command (README, "Exit codes").

namespace koopinv::app {

enum ExitCode : int {
  kSuccess = 0,
  /// Differences found (compare, runs diff); run --strict: warnings (the runs are stored).
  kDifferences = 1,
  kWarnings = 1,
  /// The input or the environment cannot be used. Nothing was done, except that runs completed
  /// before the problem are kept (and listed).
  kInvalidInput = 2,
  /// A bug: a failure koopinv did not expect.
  kInternalFailure = 3,
  /// Stopped by SIGINT (128 + 2) or SIGTERM (128 + 15): completed runs are kept, no partial run
  /// is stored.
  kInterrupted = 130,
  kTerminated = 143,
};

}  // namespace koopinv::app
