find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of core link core only: they prove the mathematics needs nothing else.
add_executable(koopinv_core_tests
  core/test_plant.cpp
  core/test_reference.cpp
  core/test_random_stream.cpp
  core/test_simulation.cpp
  core/test_identification.cpp
  core/test_tracking.cpp
  core/test_paper_numbers.cpp
  core/test_model_inverse.cpp
  core/test_regularisation.cpp
  core/test_differentiator.cpp
)
target_link_libraries(koopinv_core_tests PRIVATE koopinv_core GTest::gtest_main)
gtest_discover_tests(koopinv_core_tests DISCOVERY_TIMEOUT 60)

add_executable(koopinv_app_tests
  app/test_study_file.cpp
  app/test_run_database.cpp
  app/test_beyond_paper.cpp
  app/test_csv_table.cpp
)
target_link_libraries(koopinv_app_tests PRIVATE koopinv_app GTest::gtest_main)
gtest_discover_tests(koopinv_app_tests DISCOVERY_TIMEOUT 60)

# End-to-end tests run the real binary.
add_executable(koopinv_cli_tests
  cli/test_cli.cpp
  cli/test_rig_cli.cpp
)
target_link_libraries(koopinv_cli_tests PRIVATE Qt6::Core GTest::gtest_main)
target_include_directories(koopinv_cli_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(koopinv_cli_tests PRIVATE
  KOOPINV_BINARY="$<TARGET_FILE:koopinv>"
  KOOPINV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(koopinv_cli_tests koopinv)
gtest_discover_tests(koopinv_cli_tests DISCOVERY_TIMEOUT 60)

# Rendering tests (reports/): real offscreen Qt, real OSMesa.
add_subdirectory(reports)

# The run database through the real binary; opens the files with SQLite itself to look inside.
add_executable(koopinv_runs_cli_tests
  cli/test_runs_cli.cpp
)
target_link_libraries(koopinv_runs_cli_tests PRIVATE Qt6::Core SQLite::SQLite3 GTest::gtest_main)
target_include_directories(koopinv_runs_cli_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(koopinv_runs_cli_tests PRIVATE
  KOOPINV_BINARY="$<TARGET_FILE:koopinv>"
  KOOPINV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(koopinv_runs_cli_tests koopinv)
gtest_discover_tests(koopinv_runs_cli_tests DISCOVERY_TIMEOUT 60)

# Reports through the real binary: report.pdf and the figures checked with poppler
# (pdfinfo, pdffonts, pdftoppm, pdftotext) and by their pixels; the database changed with
# SQLite itself to show that a report draws what is stored.
add_executable(koopinv_report_cli_tests
  cli/test_report_cli.cpp
  cli/test_report_beyond_cli.cpp
)
target_link_libraries(koopinv_report_cli_tests PRIVATE Qt6::Core Qt6::Gui SQLite::SQLite3 GTest::gtest_main)
target_include_directories(koopinv_report_cli_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(koopinv_report_cli_tests PRIVATE
  KOOPINV_BINARY="$<TARGET_FILE:koopinv>"
  KOOPINV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(koopinv_report_cli_tests koopinv)
gtest_discover_tests(koopinv_report_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Figure comparison (koopinv compare).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/compare/CMakeLists.txt)
  add_subdirectory(compare)
endif()
