# One ctest entry for the whole executable: its suites render their synthetic sequences once
# (SetUpTestSuite) instead of once per discovered test.
add_executable(integration_tests bench_test.cpp cli_end_to_end_test.cpp dense_map_run_test.cpp
                                 enhance_test.cpp fault_test.cpp map_persistence_test.cpp mono_test.cpp
                                 map_growth_test.cpp multi_session_test.cpp report_test.cpp
                                 slam_test.cpp stereo_test.cpp viewer_test.cpp)
target_link_libraries(integration_tests PRIVATE stillslam stillslam_test_support stillslam_warnings
                                                GTest::gtest GTest::gtest_main)
add_dependencies(integration_tests stillslam_cli)
add_test(NAME integration_tests COMMAND integration_tests)
set_tests_properties(integration_tests PROPERTIES LABELS integration TIMEOUT 3000)
