# app: the command line, study files, orchestration, the run database, the real-plant file
# formats. Links core, common, Qt6 Core and SQLite; of reports/ it includes only the plain types
# of the report model and the drawing module's interface (reports/render_module.h), and loads
# the module itself at run time (report/render_module_loader.h). One folder a room:
#   study/  parse and resolve study files, the built-in studies
#   run/    execute runs on a thread pool, their text and JSON forms
#   store/  SQLite and the run database, the stored form of a run
#   report/ reports of stored runs
#   rig/    the plan and measurement file formats of the real-plant commands
#   cli/    dispatch and one file per command
file(GLOB KOOPINV_BUILTIN_STUDIES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/studies/*.json)

add_library(koopinv_app STATIC)
foreach(room study run store report rig cli)
  add_subdirectory(${room})
endforeach()
set_target_properties(koopinv_app PROPERTIES AUTOMOC OFF)
target_include_directories(koopinv_app PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(koopinv_app PUBLIC koopinv_common koopinv_core Qt6::Core SQLite::SQLite3 ${CMAKE_DL_LIBS})
add_dependencies(koopinv_app koopinv_version_header)
qt_add_resources(koopinv_app koopinv_studies
  PREFIX /studies
  BASE ${CMAKE_SOURCE_DIR}/assets/studies
  FILES ${KOOPINV_BUILTIN_STUDIES})

# One command for the user: the binary needs Qt Core, SQLite and the C++ runtime to start; the
# drawing module is built with it and found through the RUNPATH.
add_executable(koopinv main.cpp)
target_link_libraries(koopinv PRIVATE koopinv_app)
add_dependencies(koopinv koopinv_render)
# The build tree has the installed shape (bin/, lib/koopinv/), so the build uses the install
# RUNPATH as it is: no padding, whose empty entry would search the working directory.
set_target_properties(koopinv PROPERTIES
  INSTALL_RPATH "\$ORIGIN/../lib/koopinv"
  BUILD_WITH_INSTALL_RPATH ON)
