# End-to-end tests: the real binary on real studies, databases, reports and figures.
koopinv_cli_test(koopinv_cli_tests SOURCES test_cli.cpp test_rig_cli.cpp test_template_cli.cpp test_suggestions_cli.cpp
                 LIBRARIES Qt6::Core)

# The warnings of results that cannot be trusted (core/diagnostics.h) on real studies.
koopinv_cli_test(koopinv_diagnostics_cli_tests SOURCES test_diagnostics_cli.cpp LIBRARIES Qt6::Core TIMEOUT 120)

# The run database; opens the files with SQLite itself to look inside.
koopinv_cli_test(koopinv_runs_cli_tests
                 SOURCES test_runs_cli.cpp test_runs_browse_cli.cpp test_runs_diff_export_cli.cpp test_runs_errors_cli.cpp
                         test_readable_output_cli.cpp
                 LIBRARIES Qt6::Core SQLite::SQLite3)

# koopinv db merge; the shard files made from a stored run with SQLite itself.
koopinv_cli_test(koopinv_db_merge_cli_tests SOURCES test_db_merge_cli.cpp LIBRARIES Qt6::Core SQLite::SQLite3)

# Reports: report.pdf and the figures checked with poppler (pdfinfo, pdffonts, pdftoppm,
# pdftotext) and by their pixels; the database changed with SQLite itself to show that a report
# draws what is stored; the input figure and the input's metrics with store_series.
koopinv_cli_test(koopinv_report_cli_tests
                 SOURCES test_report_cli.cpp test_report_store_cli.cpp test_report_command_cli.cpp test_report_beyond_cli.cpp
                         test_report_folder_cli.cpp test_plot_cli.cpp test_report_input_cli.cpp
                 LIBRARIES Qt6::Core Qt6::Gui SQLite::SQLite3 TIMEOUT 120)

# What a report says beyond its numbers: the study's "report" member, and a database stored
# before the member existed, drawn as it was (against the golden figures).
koopinv_cli_test(koopinv_report_presentation_cli_tests SOURCES test_report_presentation_cli.cpp
                 LIBRARIES Qt6::Core Qt6::Gui TIMEOUT 120)

# The layout of the paper report's figures read from their PNGs: aligned panels, the panel count
# of a noise-free error figure, legends outside the plot areas, marks below a log axis.
koopinv_cli_test(koopinv_figure_layout_cli_tests SOURCES test_figure_layout_cli.cpp
                 LIBRARIES Qt6::Core Qt6::Gui TIMEOUT 120)

# koopinv compare on real reports, the database changed with SQLite itself to make a report
# whose data differs.
koopinv_cli_test(koopinv_compare_cli_tests SOURCES test_compare_cli.cpp test_compare_folders_cli.cpp
                 LIBRARIES Qt6::Core Qt6::Gui SQLite::SQLite3 TIMEOUT 120)

# The golden figures of the paper's studies, drawn again and compared (assets/golden/README.md).
add_test(NAME Golden.PaperFigures
  COMMAND ${CMAKE_COMMAND}
          -DKOOPINV=$<TARGET_FILE:koopinv>
          -DGOLDEN=${CMAKE_SOURCE_DIR}/assets/golden/paper-1
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden
          -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_check.cmake)
set_tests_properties(Golden.PaperFigures PROPERTIES TIMEOUT 300)

# Large studies: costs, runs stored as they complete, interruption by signals, --resume; the
# children's peak memory measured with wait4.
koopinv_cli_test(koopinv_large_studies_cli_tests SOURCES test_large_studies_cli.cpp
                 LIBRARIES Qt6::Core SQLite::SQLite3 TIMEOUT 240)

# Start-up: what each command loads (LD_DEBUG), the drawing module missing, an installed tree.
koopinv_cli_test(koopinv_startup_cli_tests SOURCES test_startup_cli.cpp LIBRARIES Qt6::Core TIMEOUT 180)
target_compile_definitions(koopinv_startup_cli_tests PRIVATE
  KOOPINV_CMAKE_COMMAND="${CMAKE_COMMAND}"
  KOOPINV_BUILD_DIR="${CMAKE_BINARY_DIR}")
