// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_overlay.h
/// The 2D part of the surface figure (internal to reports/surface), drawn with QPainter over
/// the GL image at the requested size: the layout's texts (tick labels, axis titles, the title)
/// and the vertical colour bar with its frame, tick marks, tick labels and the z axis title.
/// No GL; safe to run concurrently.

#include <QImage>
#include <QString>

#include "reports/surface/surface_layout.h"
#include "reports/surface/surface_mesh.h"

namespace koopinv::reports::surface {

/// Draws the texts and the colour bar of `layout` onto `image` (of the layout's size).
void drawOverlay(QImage& image, const Layout& layout, const Mesh& mesh, const QString& zLabel);

}  // namespace koopinv::reports::surface
