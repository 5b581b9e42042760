// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file cli.h
/// The koopinv command line: `koopinv --help | --version | COMMAND ...`, each command in a file
/// of its own (commands.h lists them). Output goes to stdout, messages to stderr; a rejected
/// input (InputError, UsageError) is named on stderr with exit code 2, anything else is an
/// internal failure, exit code 3 (exit_codes.h).

#include <QStringList>

namespace koopinv::app {

/// Runs the command in `arguments` (arguments[0] is the program) and returns its exit code.
int runCli(const QStringList& arguments);

}  // namespace koopinv::app
