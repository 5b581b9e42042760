# koopinv: data-driven output tracking of linear non-minimum-phase systems.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(koopinv VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(KOOPINV_BUILD_TESTS "Build the test suite" ON)
option(KOOPINV_BUILD_BENCH "Build the benchmarks" ON)

# Floating-point results must not depend on the machine's instruction set: no -march=native,
# no -ffast-math. Release keeps -O2/-O3 only.
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# QCustomPlot must be found after Qt6 with PrintSupport (DEPENDENCIES.md).
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets PrintSupport)
find_package(QCustomPlotQt6 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET GLOBAL osmesa)
find_package(SQLite3 REQUIRED)
# zlib: the CRCs of PNG chunks checked by koopinv compare.
find_package(ZLIB REQUIRED)

# The code version (git describe, dirty flag) is regenerated at every build.
add_custom_target(koopinv_version_header
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/koopinv_version.h
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/koopinv_version.h
  COMMENT "Recording the code version")

add_subdirectory(core)
add_subdirectory(common)
add_subdirectory(reports)
add_subdirectory(app)

# An installed tree keeps the build tree's shape: bin/koopinv finds lib/koopinv/libkoopinv-render.so
# through its RUNPATH, $ORIGIN/../lib/koopinv.
install(TARGETS koopinv RUNTIME DESTINATION bin)
install(TARGETS koopinv_render LIBRARY DESTINATION lib/koopinv)
# The man page, the bash completion, the documentation (cmake/install.cmake); make package's
# Debian package of them all (cmake/debian_package.cmake).
include(cmake/install.cmake)
include(cmake/debian_package.cmake)

if(KOOPINV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KOOPINV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
