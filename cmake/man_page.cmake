# The man page koopinv.1.gz from koopinv's own help: help2man turns `koopinv --help` into
# NAME, SYNOPSIS, DESCRIPTION and OPTIONS; INCLUDE adds what the help does not say
# (ENVIRONMENT, FILES, SEE ALSO), and COMMANDS holds `koopinv help CMD` of every command, as
# printed. The date is the last commit's (SOURCE_DATE_EPOCH), so that a build of one commit
# gives the same bytes.
#   cmake -DKOOPINV=bin/koopinv -DHELP2MAN=help2man -DGZIP=gzip -DINCLUDE=koopinv.h2m
#         -DSOURCE_DIR=src -DOUTPUT=man/koopinv.1.gz -P man_page.cmake
# SPDX-License-Identifier: GPL-3.0-or-later
foreach(argument KOOPINV HELP2MAN GZIP INCLUDE SOURCE_DIR OUTPUT)
  if(NOT ${argument})
    message(FATAL_ERROR "man_page.cmake: -D${argument}=... is required")
  endif()
endforeach()

function(koopinv_output out)
  execute_process(COMMAND "${KOOPINV}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man page: koopinv ${ARGN} exited ${rc}: ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# The commands: the indented words of the Commands sections of --help (the bash completion
# reads them the same way).
koopinv_output(help --help)
string(REGEX MATCHALL "\n  [a-z][a-z-]*" lines "${help}")
set(commands "")
foreach(line IN LISTS lines)
  string(STRIP "${line}" command)
  list(APPEND commands "${command}")
endforeach()
list(REMOVE_DUPLICATES commands)
if(NOT commands)
  message(FATAL_ERROR "man page: no command found in the output of koopinv --help")
endif()

# Each command's help as preformatted roff: backslashes and hyphen-minus escaped, and each line
# protected from being read as a request (a leading . or ') or as a help2man section ([NAME]).
set(sections "[COMMANDS]\n")
foreach(command IN LISTS commands)
  koopinv_output(text help "${command}")
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "\n$" "" text "${text}")
  string(REPLACE "\n" "\n\\&" text "${text}")
  string(REPLACE "-" "\\-" title "${command}")
  string(APPEND sections ".SS \"koopinv ${title}\"\n.nf\n\\&${text}\n.fi\n")
endforeach()
file(READ "${INCLUDE}" static)
get_filename_component(out_dir "${OUTPUT}" DIRECTORY)
set(include_file "${out_dir}/koopinv.h2m")
file(WRITE "${include_file}" "${static}${sections}")

# The first line of --version, without the libraries that follow it.
koopinv_output(version --version)
string(REGEX REPLACE "\n.*" "" version "${version}")

if(NOT DEFINED ENV{SOURCE_DATE_EPOCH})
  execute_process(COMMAND git -C "${SOURCE_DIR}" log -1 --format=%ct
                  RESULT_VARIABLE rc OUTPUT_VARIABLE epoch ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND epoch MATCHES "^[0-9]+$")
    set(ENV{SOURCE_DATE_EPOCH} "${epoch}")
  endif()
endif()

string(REGEX REPLACE "\\.gz$" "" page "${OUTPUT}")
execute_process(COMMAND "${HELP2MAN}" --no-info --no-discard-stderr
                        --name "data-driven output tracking of linear non-minimum-phase systems"
                        --section 1 --version-string "${version}"
                        --include "${include_file}" --output "${page}" "${KOOPINV}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "man page: help2man exited ${rc}: ${err}")
endif()
# Compressed as Debian ships man pages: gzip -9n records no name or time.
execute_process(COMMAND "${GZIP}" -9nc "${page}" OUTPUT_FILE "${OUTPUT}" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "man page: gzip exited ${rc}: ${err}")
endif()
