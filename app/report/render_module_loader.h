// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file render_module_loader.h
/// The drawing module (reports/render_module.h), loaded on first use. The binary finds
/// libkoopinv-render.so through its RUNPATH, $ORIGIN/../lib/koopinv: build/lib/koopinv beside
/// build/bin in the build tree, <prefix>/lib/koopinv beside <prefix>/bin when installed.
/// LD_LIBRARY_PATH is searched first, as for any library.

#include "reports/render_module.h"

namespace koopinv::app {

/// The module, loaded the first time it is asked for. Throws InputError naming the file and
/// where it was looked for when it cannot be loaded, or when it is of another build.
const reports::RenderModule& renderModule();

}  // namespace koopinv::app
