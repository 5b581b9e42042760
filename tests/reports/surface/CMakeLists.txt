# The OSMesa surface renderer.
add_executable(koopinv_reports_tests
  test_surface_renderer.cpp
)
target_link_libraries(koopinv_reports_tests PRIVATE koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_reports_tests DISCOVERY_TIMEOUT 60)

# The surface renderer must call GL only through OSMesaGetProcAddress (Qt's libOpenGL exports
# the same gl* symbols; see reports/surface/surface_renderer.h): its object file may not
# reference any gl* symbol directly.
set(_gl_symbol_check ${CMAKE_CURRENT_BINARY_DIR}/check_no_direct_gl_calls.cmake)
file(WRITE ${_gl_symbol_check} [=[
execute_process(COMMAND "${NM}" -u "${OBJECT}" OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} -u ${OBJECT} failed (${rc})")
endif()
if(NOT undefined MATCHES "OSMesaGetProcAddress")
  message(FATAL_ERROR "${OBJECT} does not use OSMesaGetProcAddress: is it the surface renderer?")
endif()
string(REGEX MATCHALL "[ \t]gl[A-Z][A-Za-z0-9_]*" direct "${undefined}")
if(direct)
  message(FATAL_ERROR "direct GL calls in ${OBJECT}: ${direct}; call GL through OSMesaGetProcAddress")
endif()
]=])
add_test(NAME SurfaceRenderer.NoDirectGlCalls
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
          "-DOBJECT=$<FILTER:$<TARGET_OBJECTS:koopinv_reports>,INCLUDE,surface_renderer>"
          -P ${_gl_symbol_check})
