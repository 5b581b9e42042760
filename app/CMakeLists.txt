# app: the command line, study files, orchestration, the run database, the real-plant file
# formats. Links core, common, reports, Qt6 Core and SQLite. One folder a room:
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
target_link_libraries(koopinv_app PUBLIC koopinv_reports koopinv_common koopinv_core Qt6::Core SQLite::SQLite3)
add_dependencies(koopinv_app koopinv_version_header)
qt_add_resources(koopinv_app koopinv_studies
  PREFIX /studies
  BASE ${CMAKE_SOURCE_DIR}/assets/studies
  FILES ${KOOPINV_BUILTIN_STUDIES})

add_executable(koopinv main.cpp)
target_link_libraries(koopinv PRIVATE koopinv_app Qt6::Widgets)
