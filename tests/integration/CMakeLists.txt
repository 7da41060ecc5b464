# One ctest entry per test suite (cmake/StillslamTestSuites.cmake): a suite renders its synthetic
# sequences once (SetUpTestSuite), and `ctest -j 2` runs two suites at a time (the integration
# step is most of the test command's time).
add_executable(integration_tests bench_test.cpp cli_end_to_end_test.cpp dense_map_run_test.cpp
                                 enhance_test.cpp fault_test.cpp map_persistence_test.cpp mono_test.cpp
                                 map_growth_test.cpp multi_session_test.cpp report_test.cpp
                                 slam_test.cpp stereo_test.cpp viewer_test.cpp)
target_link_libraries(integration_tests PRIVATE stillslam stillslam_test_support stillslam_warnings
                                                GTest::gtest GTest::gtest_main)
add_dependencies(integration_tests stillslam_cli)
stillslam_add_suite_tests(integration_tests LABELS integration PREFIX integration. TIMEOUT 3000)
stillslam_unity_build(integration_tests ${PROJECT_SOURCE_DIR}/tests)
