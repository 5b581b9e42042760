// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file version.h
/// The version of this build of koopinv, as every output names it: the project version and the
/// git description of the tree it was built from (`git describe --always --tags --dirty`,
/// recorded at build time by cmake/version.cmake).

#include <QString>

namespace koopinv {

/// "koopinv 0.1.0 (ab727b8)": what made a file, a plan or a figure.
QString softwareName();

/// The git description of the build ("ab727b8", "ab727b8-dirty"; "unknown" without git).
QString codeVersion();

/// Whether the build's tree had uncommitted changes.
bool codeDirty();

}  // namespace koopinv
