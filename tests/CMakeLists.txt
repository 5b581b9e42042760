# The tests mirror the source tree: core/, common/, app/ (study/, store/, rig/), reports/ (surface/,
# compare/), and cli/, the end-to-end tests of the real binary; assets/ checks the study file's
# JSON Schema; package/ tests the Debian package.
find_package(GTest REQUIRED)
include(GoogleTest)

# An end-to-end test program: it runs the real binary KOOPINV_BINARY, with the source tree at
# KOOPINV_SOURCE_DIR (studies, docs, golden figures), and links only what it uses to look at
# the results (Qt to read files, SQLite to open the database itself).
function(koopinv_cli_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    KOOPINV_BINARY="$<TARGET_FILE:koopinv>"
    KOOPINV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${name} koopinv)
  if(T_TIMEOUT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(common)
add_subdirectory(app)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(assets)
add_subdirectory(slurm)
add_subdirectory(package)
