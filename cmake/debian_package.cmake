# make package: a Debian package of the installed tree (cmake/install.cmake), with CPack's DEB
# generator. Its Depends are what dpkg-shlibdeps finds for bin/koopinv and for the drawing
# module lib/koopinv/libkoopinv-render.so (CPack runs it on every ELF file of the package, so
# the module's libraries are found although the binary loads it with dlopen), plus OSMesa,
# which the module itself loads with dlopen by its soname: no ELF file names it, so its
# package is looked up here, with the dependency its shlibs file declares.
# SPDX-License-Identifier: GPL-3.0-or-later
set(KOOPINV_PACKAGE_MAINTAINER "koopinv maintainers <koopinv@localhost>"
    CACHE STRING "The Maintainer field of the Debian package")

# The Debian dependency of the shared library SONAME (libOSMesa.so.8) in DIR: its package, with
# the version its shlibs file declares ("libosmesa6 (>= 10.2~)"), into OUT; empty when dpkg
# does not know the file.
function(koopinv_debian_dependency soname dir out)
  set(${out} "" PARENT_SCOPE)
  find_program(KOOPINV_DPKG_QUERY dpkg-query)
  if(NOT KOOPINV_DPKG_QUERY)
    return()
  endif()
  file(REAL_PATH "${dir}/${soname}" real)
  foreach(path "${dir}/${soname}" "${real}")
    execute_process(COMMAND ${KOOPINV_DPKG_QUERY} -S "${path}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE owner ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(rc EQUAL 0)
      break()
    endif()
  endforeach()
  if(NOT rc EQUAL 0 OR NOT owner MATCHES "^([^:, ]+)")
    return()
  endif()
  set(package "${CMAKE_MATCH_1}")
  set(dependency "${package}")
  execute_process(COMMAND ${KOOPINV_DPKG_QUERY} --control-path "${package}" shlibs
                  RESULT_VARIABLE rc OUTPUT_VARIABLE shlibs ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  # A shlibs line: "libOSMesa 8 libosmesa6 (>= 10.2~)".
  if(rc EQUAL 0 AND EXISTS "${shlibs}" AND soname MATCHES "^(.+)\\.so\\.(.+)$")
    file(STRINGS "${shlibs}" lines REGEX "^${CMAKE_MATCH_1} ${CMAKE_MATCH_2} ")
    list(GET lines 0 line)
    if(line MATCHES "^[^ ]+ [^ ]+ (.+)$")
      set(dependency "${CMAKE_MATCH_1}")
    endif()
  endif()
  set(${out} "${dependency}" PARENT_SCOPE)
endfunction()

# The soname the module opens is the one reports/CMakeLists.txt compiles in.
get_target_property(_koopinv_report_definitions koopinv_reports COMPILE_DEFINITIONS)
if(NOT _koopinv_report_definitions MATCHES "KOOPINV_OSMESA_LIBRARY=\"([^\";]+)\"")
  message(FATAL_ERROR "debian_package.cmake: koopinv_reports defines no KOOPINV_OSMESA_LIBRARY")
endif()
set(KOOPINV_OSMESA_SONAME "${CMAKE_MATCH_1}")
koopinv_debian_dependency("${KOOPINV_OSMESA_SONAME}" "${OSMesa_LIBDIR}" KOOPINV_OSMESA_DEPENDENCY)
if(NOT KOOPINV_OSMESA_DEPENDENCY)
  message(STATUS "Debian package: no Debian package holds ${OSMesa_LIBDIR}/${KOOPINV_OSMESA_SONAME}; "
                 "make package names no OSMesa dependency")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME koopinv)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "data-driven output tracking of linear non-minimum-phase systems")
# The control file's long description: lines of at most 80 characters, as Debian wants them.
string(JOIN "\n" CPACK_PACKAGE_DESCRIPTION
  "koopinv computes feedforward inputs that make a linear non-minimum-phase plant"
  "track a desired output, from plant experiments alone, with the Koopman-type"
  "inverse operator of Li and Ji. It runs identification and tracking studies"
  "described by JSON study files, stores each run in an SQLite database and renders"
  "its report (PDF and PNG figures) without a display.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${KOOPINV_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${KOOPINV_OSMESA_DEPENDENCY}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
