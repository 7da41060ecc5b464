include(GoogleTest)

# stillslam_add_test(NAME LABEL SOURCES... [THREADS GTEST_FILTER]): one GoogleTest executable per
# pipeline stage. LABEL is "unit" (fast, run under the sanitizers) or "integration" (whole-system
# runs). THREADS names (a gtest filter) the tests in it that exercise our threads: the
# ThreadSanitizer build (STILLSLAM_SANITIZE_THREAD) builds only the executables that have some
# (the others are EXCLUDE_FROM_ALL there) and runs only those tests, labelled "threads".
# WHOLE_SUITES (last) names suites that are one ctest entry each instead of one per test: ctest
# runs every entry in a process of its own, and these suites render synthetic frames in
# SetUpTestSuite, which then happens once for the suite rather than once per test.
#
# An executable whose label is not in STILLSLAM_TEST_LABELS is not built at all.
function(stillslam_add_test name label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "THREADS" "WHOLE_SUITES")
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
    set(whole_suites "")
    foreach(suite IN LISTS arg_WHOLE_SUITES)
      add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
      set_tests_properties(${suite} PROPERTIES LABELS ${label})
      list(APPEND whole_suites "${suite}.*")
    endforeach()
    set(discovered "")
    if(whole_suites)
      list(JOIN whole_suites ":" joined)
      set(discovered TEST_FILTER "-${joined}")
    endif()
    gtest_discover_tests(${name} ${discovered} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  elseif(arg_THREADS)
    gtest_discover_tests(${name} TEST_FILTER ${arg_THREADS}
                         PROPERTIES LABELS threads DISCOVERY_TIMEOUT 120)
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
