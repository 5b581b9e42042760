# What an installed koopinv holds besides bin/koopinv and lib/koopinv/libkoopinv-render.so
# (installed by the top-level CMakeLists.txt): the man page, the bash completion and the
# documentation, where GNUInstallDirs puts them under the prefix:
#   share/man/man1/koopinv.1.gz                   from the program's help (cmake/man_page.cmake)
#   share/bash-completion/completions/koopinv     app/completion/koopinv.bash
#   share/doc/koopinv/                            README.md, docs/, examples/, LICENSE, the
#                                                 fonts' licence, Debian's copyright file, the
#                                                 study file's JSON Schema (study.schema.json)
# No data file is read at run time: the built-in studies and the fonts are compiled in as Qt
# resources (app/CMakeLists.txt, reports/CMakeLists.txt).
# SPDX-License-Identifier: GPL-3.0-or-later
include(GNUInstallDirs)

# The man page is made by help2man, which only make install and make package install: AUTO
# makes it when help2man is found, ON requires it.
set(KOOPINV_MAN_PAGE AUTO CACHE STRING "Make and install the man page koopinv.1 with help2man: AUTO (when help2man is found), ON or OFF")
set_property(CACHE KOOPINV_MAN_PAGE PROPERTY STRINGS AUTO ON OFF)
if(NOT KOOPINV_MAN_PAGE MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "KOOPINV_MAN_PAGE: expected AUTO, ON or OFF, got '${KOOPINV_MAN_PAGE}'")
endif()
if(NOT KOOPINV_MAN_PAGE STREQUAL "OFF")
  find_program(KOOPINV_HELP2MAN help2man)
  find_program(KOOPINV_GZIP gzip)
  if(KOOPINV_HELP2MAN AND KOOPINV_GZIP)
    set(KOOPINV_MAN_FILE ${CMAKE_BINARY_DIR}/man/koopinv.1.gz)
    add_custom_command(OUTPUT ${KOOPINV_MAN_FILE}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${CMAKE_COMMAND}
              -DKOOPINV=$<TARGET_FILE:koopinv>
              -DHELP2MAN=${KOOPINV_HELP2MAN}
              -DGZIP=${KOOPINV_GZIP}
              -DINCLUDE=${CMAKE_SOURCE_DIR}/app/man/koopinv.h2m
              -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
              -DOUTPUT=${KOOPINV_MAN_FILE}
              -P ${CMAKE_SOURCE_DIR}/cmake/man_page.cmake
      DEPENDS koopinv ${CMAKE_SOURCE_DIR}/cmake/man_page.cmake ${CMAKE_SOURCE_DIR}/app/man/koopinv.h2m
      COMMENT "Making the man page koopinv.1 from koopinv's help"
      VERBATIM)
    add_custom_target(koopinv_man_page ALL DEPENDS ${KOOPINV_MAN_FILE})
    install(FILES ${KOOPINV_MAN_FILE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  elseif(KOOPINV_MAN_PAGE STREQUAL "ON")
    message(FATAL_ERROR "KOOPINV_MAN_PAGE=ON: help2man (or gzip) not found; on Debian: apt-get install help2man "
                        "(make install and make package install it), or configure with -DKOOPINV_MAN_PAGE=OFF")
  else()
    message(STATUS "No man page: help2man not found (make install and make package install it)")
  endif()
endif()

install(FILES ${CMAKE_SOURCE_DIR}/app/completion/koopinv.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME koopinv)

install(FILES ${CMAKE_SOURCE_DIR}/README.md
              ${CMAKE_SOURCE_DIR}/LICENSE
              ${CMAKE_SOURCE_DIR}/assets/fonts/LICENSE.DejaVu
              ${CMAKE_SOURCE_DIR}/cmake/debian/copyright
              ${CMAKE_SOURCE_DIR}/assets/study.schema.json
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs ${CMAKE_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
