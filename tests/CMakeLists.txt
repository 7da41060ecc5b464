include(GoogleTest)

# Test support: where ../shared is (tests that need it skip with a clear message when absent).
add_library(stillslam_test_support INTERFACE)
target_include_directories(stillslam_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(stillslam_test_support INTERFACE
  STILLSLAM_SHARED_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/../shared"
  STILLSLAM_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  STILLSLAM_CLI_PATH="$<TARGET_FILE:stillslam_cli>")

# stillslam_add_test(NAME LABEL SOURCES...): one GoogleTest executable per pipeline stage.
# LABEL is "unit" (fast, run under the sanitizers) or "integration" (whole-system runs).
function(stillslam_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stillslam stillslam_test_support stillslam_warnings
                                        GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(stage util geometry camera settings io eval synth odometry features semantics dynamics loop map matching mapping solve optimize system report integration)
  add_subdirectory(${stage})
endforeach()
