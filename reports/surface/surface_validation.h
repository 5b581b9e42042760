// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_validation.h
/// The check of the caller's SurfaceData and image size (internal to reports/surface): every
/// rule that renderSurface documents for std::invalid_argument, with a message that names the
/// field, the value and what was expected.

#include <QSize>

#include "reports/surface/surface_data.h"

namespace koopinv::reports::surface {

/// Throws std::invalid_argument unless `d` and `size` are valid for renderSurface.
void validate(const SurfaceData& d, QSize size);

}  // namespace koopinv::reports::surface
