// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The exit codes of every koopinv command.

namespace koopinv::app {

enum ExitCode : int {
  kSuccess = 0,
  kDifferences = 1,   ///< only commands that compare
  kInvalidInput = 2,  ///< nothing else was done
  kInternalFailure = 3,
};

}  // namespace koopinv::app
