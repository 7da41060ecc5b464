include(${PROJECT_SOURCE_DIR}/cmake/StillslamTestSuites.cmake)

# stillslam_add_test(NAME LABEL SOURCES... [THREADS GTEST_FILTER]): one GoogleTest executable per
# pipeline stage, one ctest entry per suite in it (cmake/StillslamTestSuites.cmake). LABEL is
# "unit" (fast, run under the sanitizers) or "integration" (whole-system runs). THREADS names (a
# gtest filter) the tests in it that exercise our threads: the ThreadSanitizer build
# (STILLSLAM_SANITIZE_THREAD) builds only the executables that have some (the others are
# EXCLUDE_FROM_ALL there) and runs only those tests, labelled "threads".
#
# An executable whose label is not in STILLSLAM_TEST_LABELS is not built at all.
function(stillslam_add_test name label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "THREADS" "")
  if(NOT STILLSLAM_SANITIZE_THREAD AND NOT label IN_LIST STILLSLAM_TEST_LABELS)
    return()
  endif()
  set(exclude "")
  if(STILLSLAM_SANITIZE_THREAD AND NOT arg_THREADS)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${name} ${exclude} ${arg_UNPARSED_ARGUMENTS})
  set(test_main GTest::gtest_main)
  if(STILLSLAM_SANITIZE_THREAD)
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/serial_tbb_test_main.cpp)
    set(test_main "")
  endif()
  target_link_libraries(${name} PRIVATE stillslam stillslam_test_support stillslam_warnings
                                        GTest::gtest GTest::gmock ${test_main})
  stillslam_unity_build(${name} ${PROJECT_SOURCE_DIR}/tests)
  if(NOT STILLSLAM_SANITIZE_THREAD)
    stillslam_add_suite_tests(${name} LABELS ${label})
  elseif(arg_THREADS)
    stillslam_add_suite_tests(${name} LABELS threads FILTER ${arg_THREADS})
  endif()
endfunction()

foreach(stage util geometry camera settings io eval synth odometry features semantics dynamics loop map persistence matching mapping solve optimize tracking system report benchmark enhance dense viewer)
  add_subdirectory(${stage})
endforeach()
# Whole-system runs of the CLI: far too slow under ThreadSanitizer (system/ and the stages' thread
# tests cover the same threads there).
if(NOT STILLSLAM_SANITIZE_THREAD AND "integration" IN_LIST STILLSLAM_TEST_LABELS)
  add_subdirectory(integration)
endif()
