# app: the command line, study files, orchestration. Links core and Qt6.
file(GLOB KOOPINV_BUILTIN_STUDIES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/studies/*.json)

add_library(koopinv_app STATIC
  study_file.cpp
  builtin_studies.cpp
  run_executor.cpp
  run_output.cpp
  cli.cpp
  cli_support.cpp
  sqlite.cpp
  run_database.cpp
  runs_command.cpp
  report_builder.cpp
  compare_command.cpp
  csv_table.cpp
  rig_commands.cpp
)
set_target_properties(koopinv_app PROPERTIES AUTOMOC OFF)
target_include_directories(koopinv_app PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(koopinv_app PUBLIC koopinv_reports koopinv_core Qt6::Core SQLite::SQLite3)
add_dependencies(koopinv_app koopinv_version_header)
qt_add_resources(koopinv_app koopinv_studies
  PREFIX /studies
  BASE ${CMAKE_SOURCE_DIR}/assets/studies
  FILES ${KOOPINV_BUILTIN_STUDIES})

add_executable(koopinv main.cpp)
target_link_libraries(koopinv PRIVATE koopinv_app Qt6::Widgets)
