# One ctest entry per GoogleTest suite (not per test, as gtest_discover_tests makes them).
#
# Why: ctest runs every entry in a process of its own, and a test process costs more to start than
# most unit tests take to run. The test executables load OpenCV, whose image codecs pull in GDAL
# and about 150 shared libraries; under ASan + UBSan an empty process took 0.4-0.6 s, and the
# median unit test 0.62 s in all. With 799 entries the unit step spent most of its time starting
# processes; per suite it starts about 230. A suite's SetUpTestSuite (rendered synthetic frames)
# also runs once instead of once per test.
#
# The suites are listed from the built executable (--gtest_list_tests, after each link, as
# gtest_discover_tests does), so every test the executable holds runs, parameterised and typed
# ones included. An entry whose tests all skipped (none passed) is reported as skipped.
#
# stillslam_add_suite_tests(TARGET LABELS LABEL [FILTER GTEST_FILTER] [PREFIX P] [TIMEOUT S]):
#   FILTER: only these tests (each entry then names its suite's matching tests one by one);
#   PREFIX: entries are named P<suite>; TIMEOUT: seconds per entry (ctest's default otherwise).
function(stillslam_add_suite_tests target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABELS;FILTER;PREFIX;TIMEOUT" "")
  set(listing "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  set(loader "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites_include.cmake")
  add_custom_command(
    TARGET ${target} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -D "executable=$<TARGET_FILE:${target}>"
            -D "output=${listing}" -D "label=${arg_LABELS}" -D "filter=${arg_FILTER}"
            -D "prefix=${arg_PREFIX}" -D "timeout=${arg_TIMEOUT}"
            -D "working_directory=${CMAKE_CURRENT_BINARY_DIR}"
            -P "${PROJECT_SOURCE_DIR}/cmake/list_test_suites.cmake"
    BYPRODUCTS "${listing}"
    VERBATIM)
  file(WRITE "${loader}"
       "if(EXISTS \"${listing}\")\n"
       "  include(\"${listing}\")\n"
       "else()\n"
       "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${loader}")
endfunction()
