// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file surface_renderer.h
/// A 3D surface figure rendered off screen with OSMesa: "Theorem 1 made visible", the tracking
/// error as a surface over a grid of two parameters (the operator's N and dt).
///
/// What is drawn, from a fixed oblique orthographic camera (azimuth -60 deg, elevation 28 deg,
/// box aspect 1 : 1 : 0.75, so x grows towards the lower right and y towards the upper right):
///   - the three back panes of the axis box (floor and two back walls), light grey, with grid
///     lines at the ticks;
///   - the surface as a mesh of triangles, smooth-shaded with one directional light
///     (ambient 0.4, diffuse 0.6, no specular, so a pixel is viridis(t) times a light factor),
///     coloured with viridis of the normalised (log) z (a 1D texture, so the colour map holds
///     per pixel also on coarse grids), with thin grid lines on it;
///   - the x and y axes on the front floor edges and the z axis on the left vertical edge, with
///     tick marks; x and y ticks at "nice" values; z ticks at decades (labels like 1e-5) when
///     logZ is set;
///   - with QPainter after GL, at the 2D projections of the 3D tick positions: tick labels,
///     axis titles, the title, and a vertical colour bar on the right with the z ticks.
/// The geometry is rendered at twice the requested size and box-filtered down (anti-aliasing
/// without multisampling); text and the colour bar are drawn at the requested size. Font sizes
/// are the style's points at the style's logical figure size (800 x 500), scaled with the
/// image: a 1600 x 1000 image uses twice the style's point sizes.
///
/// Data convention: z has one row per y value and one column per x value, z(i, j) is the value
/// at (x[j], y[i]). A non-finite z is a missing point: the (up to four) grid cells around it are
/// not drawn, leaving a hole. With logZ, z must be positive where finite; height and colour are
/// then log10(z) and the z range is the data's range (padded when z is constant).
///
/// Link order: Qt6::Gui brings GLVND's libOpenGL, which exports the same gl* symbols as
/// libOSMesa; whichever comes first on the link line wins, and GL calls that reach libOpenGL
/// do nothing without a GLX/EGL context (a blank image, no error). libOSMesa is therefore not
/// linked at all: it is loaded (dlopen) the first time a surface is drawn, and the renderer
/// calls OSMesa through dlsym and every GL function through pointers from OSMesaGetProcAddress
/// (no object file of reports/surface references an OSMesa or gl* symbol, which
/// tests/reports/surface checks), checks glGetString(GL_VERSION)
/// after OSMesaMakeCurrent, and checks that the mesh region of the image really holds coloured
/// pixels.
///
/// Thread safety: OSMesa contexts are not safe to use concurrently in every Mesa build, so the
/// GL part of renderSurface is serialised by a mutex; the QPainter part runs concurrently.
/// Deterministic: the same data and size give the same pixels (llvmpipe is deterministic and
/// nothing depends on time).

#include <QImage>
#include <QSize>

#include "reports/surface/surface_data.h"

namespace koopinv::reports {

/// A lit, colour-mapped (viridis) mesh with a box of axes, tick labels, axis titles and a
/// colour bar, seen from a fixed oblique camera, as an opaque QImage (Format_ARGB32) of `size`.
/// Throws std::invalid_argument for invalid data (sizes that do not match, fewer than 2 points
/// per axis, coordinates not finite or not strictly increasing, no cell with four finite
/// corners, with logZ a finite z <= 0) or an empty or too large size (each side at most
/// kMaxSurfaceImageSide). Throws RenderError when no QGuiApplication exists, when OSMesa cannot
/// make a context, when GL reports an error, or when the image is blank (the renderer checks
/// that it really drew: the mesh region must contain coloured pixels).
QImage renderSurface(const SurfaceData& data, QSize size);

}  // namespace koopinv::reports
