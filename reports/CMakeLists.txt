# reports: figures and report documents, drawn from stored runs.
#   report          renderReport: every file of a report folder
#   report_model    the runs of a report as they were stored
#   figure_views    what the figures and pages show of the runs
#   figure_list     the figures of a report, their captions and plotted data
#   figures/        one function per figure, and the pieces they are built from
#   pages/          the text pages of report.pdf, as HTML
#   report_pdf      report.pdf's layout
#   sidecar         the data file beside each figure
#   figure_export   PNG and PDF files of a figure, deterministic bytes
#   style           the one style sheet: palette, fonts, sizes
#   surface/        the OSMesa surface renderer
#   compare/        figure regression (koopinv compare)
#
# OSMesa link order: Qt6::Gui brings GLVND's libOpenGL, which exports the same gl* symbols as
# libOSMesa. The renderer therefore calls GL only through OSMesaGetProcAddress, and OSMesa is
# listed first all the same.

add_library(koopinv_reports STATIC
  style.cpp
  report.cpp
  figure_views.cpp
  figure_list.cpp
  report_pdf.cpp
  sidecar.cpp
  figure_export.cpp
  figures/plot_helpers.cpp
  figures/time_figures.cpp
  figures/identification_figures.cpp
  figures/sweep_figures.cpp
  pages/html.cpp
  pages/run_pages.cpp
  pages/results_page.cpp
  pages/beyond_pages.cpp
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
