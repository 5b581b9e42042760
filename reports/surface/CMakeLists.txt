# The 3D surface figure, rendered off screen with OSMesa.
target_sources(koopinv_reports PRIVATE
  surface_renderer.cpp
)
