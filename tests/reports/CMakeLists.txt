# Rendering tests of reports/: real offscreen Qt, real OSMesa, real poppler. Each test program
# has its own main(): it chooses the offscreen platform unless one is set, constructs the
# QApplication and registers the bundled fonts before any test runs.

# reports::renderReport on a hand-built Report, the PDF date, the fonts and the colour map (and,
# run as --font-probe, what registerFonts changes in a process that has no fonts); the PNG
# encoder; the curves' strips against whole lines.
add_executable(koopinv_report_tests
  test_report.cpp
  test_pdf_date.cpp
  test_png_encoding.cpp
  test_plot_helpers.cpp
  test_error_figure.cpp
)
target_link_libraries(koopinv_report_tests PRIVATE koopinv_reports GTest::gtest)
gtest_discover_tests(koopinv_report_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(surface)
add_subdirectory(compare)
