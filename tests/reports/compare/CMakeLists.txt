# reports/compare and the sidecar reader of reports/sidecar, one test file a unit, on images
# and files made here; the calibration of the default tolerance on real figures. One program,
# whose main() builds the QApplication and registers the fonts.
add_executable(koopinv_figure_compare_tests
  test_main.cpp
  test_figure_file.cpp
  test_pixel_comparison.cpp
  test_sidecar_reader.cpp
  test_sidecar_comparison.cpp
  test_figure_comparison.cpp
  test_directory_comparison.cpp
  test_comparison_output.cpp
  test_update_plan.cpp
  test_calibration.cpp
)
target_link_libraries(koopinv_figure_compare_tests PRIVATE koopinv_app koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_figure_compare_tests DISCOVERY_TIMEOUT 60)
