# reports: figures and report documents, drawn from stored runs; the OSMesa surface renderer
# (surface/); figure comparison (compare/).
#
# OSMesa link order: Qt6::Gui brings GLVND's libOpenGL, which exports the same gl* symbols as
# libOSMesa. The renderer therefore calls GL only through OSMesaGetProcAddress, and OSMesa is
# listed first all the same.

add_library(koopinv_reports STATIC
  style.cpp
  figures.cpp
  figure_export.cpp
  report.cpp
  report_pages_beyond.cpp
  sidecar.cpp
)
add_subdirectory(surface)
add_subdirectory(compare)
# Poppler's Qt 6 bindings rasterise PDF figures in process for koopinv compare.
pkg_check_modules(PopplerQt6 REQUIRED IMPORTED_TARGET GLOBAL poppler-qt6)
target_include_directories(koopinv_reports PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(koopinv_reports PUBLIC
  PkgConfig::OSMesa
  koopinv_common
  koopinv_core
  Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6
  PkgConfig::PopplerQt6)
qt_add_resources(koopinv_reports koopinv_fonts
  PREFIX /fonts
  BASE ${CMAKE_SOURCE_DIR}/assets/fonts
  FILES ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans-Bold.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans-Oblique.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSansMono.ttf)
