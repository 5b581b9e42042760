# Unit tests of app/: study files, the run database on real SQLite files, the CSV formats, and
# the acceptance numbers of the built-in studies as `koopinv run` computes them.
add_executable(koopinv_app_tests
  study/test_study_file.cpp
  study/test_builtin_studies.cpp
  study/test_case_merge.cpp
  study/test_bad_study.cpp
  store/test_run_database.cpp
  store/test_run_database_refusals.cpp
  store/test_run_database_runs.cpp
  store/test_shard_merge.cpp
  rig/test_csv_table.cpp
  rig/test_measurements.cpp
  test_beyond_paper.cpp
  test_pinned_numbers.cpp
)
target_link_libraries(koopinv_app_tests PRIVATE koopinv_app GTest::gtest_main)
gtest_discover_tests(koopinv_app_tests DISCOVERY_TIMEOUT 60)
