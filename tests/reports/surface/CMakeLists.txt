# The OSMesa surface renderer (reports/surface/), on its real pixels, and the report's figure
# against its layout.
add_executable(koopinv_reports_tests
  test_surface_renderer.cpp
  test_surface_figure.cpp
)
target_link_libraries(koopinv_reports_tests PRIVATE koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_reports_tests DISCOVERY_TIMEOUT 60)

# Its GL-free steps, one test file per source file: ticks, mesh, camera and layout.
add_executable(koopinv_surface_geometry_tests
  test_surface_ticks.cpp
  test_surface_mesh.cpp
  test_surface_layout.cpp
  surface_geometry_main.cpp
)
target_link_libraries(koopinv_surface_geometry_tests PRIVATE koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_surface_geometry_tests DISCOVERY_TIMEOUT 60)

# Only reports/surface/surface_osmesa.cpp may call GL, and only through OSMesaGetProcAddress of
# a libOSMesa it loads itself (Qt's libOpenGL exports the same gl* symbols; see
# reports/surface/surface_renderer.h): no object file of reports/surface may reference a gl* or
# an OSMesa symbol, and surface_osmesa's must take OSMesa from dlopen and dlsym.
set(_gl_symbol_check ${CMAKE_CURRENT_BINARY_DIR}/check_no_direct_gl_calls.cmake)
file(WRITE ${_gl_symbol_check} [=[
string(REPLACE "|" ";" objects "${OBJECTS}")
set(gl_objects 0)
foreach(object IN LISTS objects)
  execute_process(COMMAND "${NM}" -u "${object}" OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -u ${object} failed (${rc})")
  endif()
  get_filename_component(name "${object}" NAME)
  if(name MATCHES "^${GL_SOURCE}\\.")
    math(EXPR gl_objects "${gl_objects} + 1")
    if(NOT undefined MATCHES "dlsym")
      message(FATAL_ERROR "${object} does not load OSMesa with dlsym: is it the surface renderer's GL?")
    endif()
  endif()
  string(REGEX MATCHALL "[ \t]OSMesa[A-Za-z0-9_]*" osmesa "${undefined}")
  if(osmesa)
    message(FATAL_ERROR "OSMesa linked in ${object}: ${osmesa}; ${GL_SOURCE} loads OSMesa on first use (dlopen)")
  endif()
  string(REGEX MATCHALL "[ \t]gl[A-Z][A-Za-z0-9_]*" direct "${undefined}")
  if(direct)
    message(FATAL_ERROR "direct GL calls in ${object}: ${direct}; call GL through OSMesaGetProcAddress in ${GL_SOURCE}")
  endif()
endforeach()
if(NOT gl_objects EQUAL 1)
  message(FATAL_ERROR "expected one object file of ${GL_SOURCE} among the surface renderer's, found ${gl_objects} in: ${OBJECTS}")
endif()
]=])
add_test(NAME SurfaceRenderer.NoDirectGlCalls
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DGL_SOURCE=surface_osmesa.cpp
          "-DOBJECTS=$<JOIN:$<FILTER:$<TARGET_OBJECTS:koopinv_reports>,INCLUDE,/surface/[^/]+$>,|>"
          -P ${_gl_symbol_check})
