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
# OSMesa is not linked: surface/surface_osmesa.cpp loads it (dlopen, by its soname) the first
# time a surface is drawn, because libOSMesa maps LLVM and z3, tens of milliseconds of start-up
# for every report without a surface. That also settles the link-order pitfall (Qt6::Gui brings
# GLVND's libOpenGL, which exports the same gl* symbols): GL is called only through
# OSMesaGetProcAddress of the library loaded.

add_library(koopinv_reports STATIC
  report.cpp
  figure_list.cpp
  report_pdf.cpp
  quick_plot.cpp
)
foreach(room base figures surface pages compare)
  add_subdirectory(${room})
endforeach()
# Poppler's Qt 6 bindings rasterise PDF figures in process for koopinv compare.
pkg_check_modules(PopplerQt6 REQUIRED IMPORTED_TARGET GLOBAL poppler-qt6)
target_include_directories(koopinv_reports PUBLIC ${CMAKE_SOURCE_DIR})
file(REAL_PATH "${OSMesa_LINK_LIBRARIES}" _osmesa_file)
get_filename_component(_osmesa_name "${_osmesa_file}" NAME)
if(NOT _osmesa_name MATCHES "^(lib[^.]+\\.so\\.[0-9]+)")
  message(FATAL_ERROR "OSMesa: cannot tell the soname of ${_osmesa_file}")
endif()
target_compile_definitions(koopinv_reports PRIVATE KOOPINV_OSMESA_LIBRARY="${CMAKE_MATCH_1}")
target_include_directories(koopinv_reports PRIVATE ${OSMesa_INCLUDE_DIRS})
target_link_libraries(koopinv_reports PUBLIC
  ${CMAKE_DL_LIBS}
  koopinv_common
  koopinv_core
  Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6
  PkgConfig::PopplerQt6
  ZLIB::ZLIB)
qt_add_resources(koopinv_reports koopinv_fonts
  PREFIX /fonts
  BASE ${CMAKE_SOURCE_DIR}/assets/fonts
  FILES ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans-Bold.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSans-Oblique.ttf
        ${CMAKE_SOURCE_DIR}/assets/fonts/DejaVuSansMono.ttf)

# The drawing module, libkoopinv-render.so (render_module.h): the one part of koopinv that links
# Qt Gui and Widgets, QCustomPlot, OSMesa and poppler, loaded by the binary when a command draws.
# It exports its entry point alone: the static libraries inside it keep their symbols to
# themselves (--exclude-libs), so the module's copy of core and common never binds to the
# binary's.
add_library(koopinv_render MODULE render_module.cpp)
target_link_libraries(koopinv_render PRIVATE koopinv_reports)
set_target_properties(koopinv_render PROPERTIES
  PREFIX lib
  OUTPUT_NAME koopinv-render
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/koopinv
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_options(koopinv_render PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
