# reports: figures and report documents, drawn from stored runs. Data flows one way, from the
# rooms at the bottom to report.h at the top:
#   base/       what every part builds on: the report model (report_model.h) and what figures
#               and pages show of it (figure_views.h), the style sheet, the figure files and
#               their sidecars
#   figures/    one function per figure, and the plot pieces they share
#   surface/    the OSMesa surface renderer
#   pages/      the text pages of report.pdf, as HTML
#   compare/    figure regression (koopinv compare)
#   figure_list the figures of a report, their captions and plotted data
#   report_pdf  report.pdf's layout
#   report      renderReport: every file of a report folder
#
# OSMesa link order: Qt6::Gui brings GLVND's libOpenGL, which exports the same gl* symbols as
# libOSMesa. The renderer therefore calls GL only through OSMesaGetProcAddress, and OSMesa is
# listed first all the same.

add_library(koopinv_reports STATIC
  report.cpp
  figure_list.cpp
  report_pdf.cpp
)
foreach(room base figures surface pages compare)
  add_subdirectory(${room})
endforeach()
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
