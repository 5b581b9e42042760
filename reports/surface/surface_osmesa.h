// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_osmesa.h
/// The GL part of the surface figure (internal to reports/surface): the back panes, the lit,
/// colour-mapped mesh and the axes with their tick marks, drawn with OSMesa into memory. The
/// only file of the renderer that calls GL, and only through pointers from
/// OSMesaGetProcAddress (see the link-order note in surface_renderer.h); this header includes
/// no GL header.
///
/// The geometry is rendered at twice the requested size and box-filtered down (anti-aliasing
/// without multisampling). The call checks glGetString(GL_VERSION) after OSMesaMakeCurrent,
/// collects GL's error flags, and checks that the mesh region holds coloured pixels (not a
/// blank image). Calls are serialised by a mutex: OSMesa contexts are not safe to use
/// concurrently in every Mesa build.

#include <QImage>
#include <QSize>

#include "reports/surface/surface_layout.h"
#include "reports/surface/surface_mesh.h"

namespace koopinv::reports::surface {

/// The panes, mesh and axes of `layout` as an opaque image of `size` (no text, no colour bar).
/// Throws RenderError when OSMesa cannot make a context, GL reports an error or the image is
/// blank.
QImage renderGeometry(const Mesh& mesh, const Layout& layout, QSize size);

}  // namespace koopinv::reports::surface
