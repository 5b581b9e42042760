// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The koopinv command line:
///
///     koopinv --help | --version
///     koopinv studies [--json]                  the built-in studies
///     koopinv studies show NAME                 the study file, a template for users
///     koopinv run [STUDY...] [--seed N | --seeds A-B] [--threads N] [--check] [--json]
///
/// Output goes to stdout, messages to stderr. Exit codes: app/exit_codes.h.

#include <QStringList>

namespace koopinv::app {

/// Runs the command in `arguments` (arguments[0] is the program) and returns its exit code.
int runCli(const QStringList& arguments);

}  // namespace koopinv::app
