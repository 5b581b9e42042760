# The 3D surface figure, rendered off screen with OSMesa (the public API: surface_renderer.h).
# One step per file; the internal headers declare what the steps share:
#   surface_validation   the check of the caller's data and image size
#   surface_ticks        "nice" linear ticks and decade ticks, with their labels
#   surface_mesh         the surface in box coordinates: positions, normals, holes, colour t
#   surface_camera.h     the axis box and the fixed oblique camera (header only)
#   surface_layout       fonts and sizes, axes, camera scale, text positions, colour bar
#   surface_osmesa       the only GL: panes, mesh and axes, supersampled, checked not blank
#   surface_overlay      QPainter: texts and the colour bar
#   surface_renderer     renderSurface, the steps in order
# Only surface_osmesa.cpp may call GL, and only through OSMesaGetProcAddress
# (tests/reports/surface checks the object files).
target_sources(koopinv_reports PRIVATE
  surface_validation.cpp
  surface_ticks.cpp
  surface_mesh.cpp
  surface_layout.cpp
  surface_osmesa.cpp
  surface_overlay.cpp
  surface_renderer.cpp
)
