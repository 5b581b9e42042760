# reports/compare on images drawn here, and the calibration of the default tolerance on real
# figures.
add_executable(koopinv_figure_compare_tests
  test_figure_compare.cpp
)
target_link_libraries(koopinv_figure_compare_tests PRIVATE koopinv_app koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_figure_compare_tests DISCOVERY_TIMEOUT 60)
