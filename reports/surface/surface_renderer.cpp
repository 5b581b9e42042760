// SPDX-License-Identifier: GPL-3.0-or-later
// renderSurface: the steps of the figure, each in its own file of reports/surface (see its
// CMakeLists.txt): validate, mesh, layout, GL geometry, then text and colour bar with QPainter.
#include "reports/surface/surface_renderer.h"

#include <mutex>

#include <QGuiApplication>

#include "reports/base/style.h"
#include "reports/surface/surface_layout.h"
#include "reports/surface/surface_mesh.h"
#include "reports/surface/surface_osmesa.h"
#include "reports/surface/surface_overlay.h"
#include "reports/surface/surface_validation.h"

namespace koopinv::reports {

QImage renderSurface(const SurfaceData& data, QSize size) {
  surface::validate(data, size);
  if (!QGuiApplication::instance())
    throw RenderError("renderSurface needs a QGuiApplication (or QApplication) for its text");
  {
    static std::mutex fontsMutex;  // registerFonts() is not safe to call concurrently
    const std::lock_guard<std::mutex> lock(fontsMutex);
    registerFonts();
  }
  const surface::Mesh mesh = surface::buildMesh(data);
  const surface::Layout layout = surface::layoutFor(data, mesh, size);
  QImage image = surface::renderGeometry(mesh, layout, size);
  surface::drawOverlay(image, layout, mesh, data.zLabel);
  return image.convertToFormat(QImage::Format_ARGB32);
}

}  // namespace koopinv::reports
