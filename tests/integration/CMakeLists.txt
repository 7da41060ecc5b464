# One ctest entry per test suite, found in the sources: a suite renders its synthetic sequences
# once (SetUpTestSuite), as it would not with one entry per discovered test, and `ctest -j 2`
# runs two suites at a time (the integration step is most of the test command's time).
add_executable(integration_tests bench_test.cpp cli_end_to_end_test.cpp dense_map_run_test.cpp
                                 enhance_test.cpp fault_test.cpp map_persistence_test.cpp mono_test.cpp
                                 map_growth_test.cpp multi_session_test.cpp report_test.cpp
                                 slam_test.cpp stereo_test.cpp viewer_test.cpp)
target_link_libraries(integration_tests PRIVATE stillslam stillslam_test_support stillslam_warnings
                                                GTest::gtest GTest::gtest_main)
add_dependencies(integration_tests stillslam_cli)
get_target_property(integration_sources integration_tests SOURCES)
set(integration_suites "")
foreach(source IN LISTS integration_sources)
  file(STRINGS "${source}" suite_lines REGEX "^TEST(_F)?\\(")
  foreach(line IN LISTS suite_lines)
    string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
    list(APPEND integration_suites "${suite}")
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${source}")
endforeach()
list(REMOVE_DUPLICATES integration_suites)
foreach(suite IN LISTS integration_suites)
  add_test(NAME integration.${suite} COMMAND integration_tests --gtest_filter=${suite}.*)
  set_tests_properties(integration.${suite} PROPERTIES LABELS integration TIMEOUT 3000)
endforeach()
stillslam_unity_build(integration_tests ${PROJECT_SOURCE_DIR}/tests)
