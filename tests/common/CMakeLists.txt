# common/: the errors, files, texts and codec that app/ and reports/ share. Qt Core only.
add_executable(koopinv_common_tests
  test_files.cpp
  test_json_duplicate_key.cpp
  test_suggestion.cpp
  test_text.cpp
)
target_link_libraries(koopinv_common_tests PRIVATE koopinv_common GTest::gtest_main)
gtest_discover_tests(koopinv_common_tests DISCOVERY_TIMEOUT 60)
