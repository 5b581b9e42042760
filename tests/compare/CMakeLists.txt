# koopinv compare. Two programs:
# - koopinv_figure_compare_tests: reports/figure_compare on images drawn here, and the
#   calibration of the default tolerance on real figures (its own main(): offscreen QApplication,
#   the bundled fonts registered);
# - koopinv_compare_cli_tests: the real binary on real reports, the database changed with SQLite
#   itself to make a report whose data differs.
add_executable(koopinv_figure_compare_tests
  test_figure_compare.cpp
)
target_link_libraries(koopinv_figure_compare_tests PRIVATE koopinv_app koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_figure_compare_tests DISCOVERY_TIMEOUT 60)

add_executable(koopinv_compare_cli_tests
  test_compare_cli.cpp
)
target_link_libraries(koopinv_compare_cli_tests PRIVATE Qt6::Core Qt6::Gui SQLite::SQLite3 GTest::gtest_main)
target_include_directories(koopinv_compare_cli_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(koopinv_compare_cli_tests PRIVATE
  KOOPINV_BINARY="$<TARGET_FILE:koopinv>"
  KOOPINV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(koopinv_compare_cli_tests koopinv)
gtest_discover_tests(koopinv_compare_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The golden figures of the paper's studies, drawn again and compared (assets/golden/README.md).
add_test(NAME Golden.PaperFigures
  COMMAND ${CMAKE_COMMAND}
          -DKOOPINV=$<TARGET_FILE:koopinv>
          -DGOLDEN=${CMAKE_SOURCE_DIR}/assets/golden/paper-1
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden
          -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_check.cmake)
set_tests_properties(Golden.PaperFigures PROPERTIES TIMEOUT 300)
