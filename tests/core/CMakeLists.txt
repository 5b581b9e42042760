# Unit tests of core link core only: they prove the mathematics needs nothing else.
add_executable(koopinv_core_tests
  test_plant.cpp
  test_reference.cpp
  test_random_stream.cpp
  test_simulation.cpp
  test_simulation_paths.cpp
  test_koopman_operator.cpp
  test_operator_fit.cpp
  test_identification.cpp
  test_study.cpp
  test_tracking.cpp
  test_paper_numbers.cpp
  test_model_inverse.cpp
  test_regularisation.cpp
  test_differentiator.cpp
  test_work_pool.cpp
  test_case_schedule.cpp
  test_cost.cpp
)
target_link_libraries(koopinv_core_tests PRIVATE koopinv_core GTest::gtest_main)
gtest_discover_tests(koopinv_core_tests DISCOVERY_TIMEOUT 60)
