# cmake -P script run after a test executable links (see StillslamTestSuites.cmake): writes
# ${output}, the ctest entries of ${executable}, one per GoogleTest suite.
#   -D executable=... -D output=... -D label=... -D filter=... -D prefix=... -D timeout=...
#   -D working_directory=...
set(list_arguments --gtest_list_tests)
if(filter)
  list(APPEND list_arguments "--gtest_filter=${filter}")
endif()
execute_process(
  COMMAND "${executable}" ${list_arguments}
  WORKING_DIRECTORY "${working_directory}"
  TIMEOUT 120
  RESULT_VARIABLE result
  OUTPUT_VARIABLE listing
  ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "listing the tests of ${executable} failed (${result}):\n${listing}${errors}")
endif()

# --gtest_list_tests prints "Suite." (then "  # TypeParam = ..." for typed suites) and under it
# "  Test" (then "  # GetParam() = ..."); gtest_main's "Running main() from ..." line comes first.
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
set(suite "")
foreach(line IN LISTS lines)
  string(REGEX REPLACE " +#.*$" "" line "${line}")
  if(line MATCHES "^([^ ]+)\\.$")
    set(suite "${CMAKE_MATCH_1}")
    list(APPEND suites "${suite}")
    set(tests_of_${suite} "")
  elseif(suite AND line MATCHES "^  ([^ ]+)$")
    list(APPEND tests_of_${suite} "${suite}.${CMAKE_MATCH_1}")
  endif()
endforeach()

set(content "# Written by cmake/list_test_suites.cmake from ${executable} --gtest_list_tests\n")
foreach(suite IN LISTS suites)
  if(NOT tests_of_${suite})
    continue()
  endif()
  if(filter)
    list(JOIN tests_of_${suite} ":" suite_filter)
  else()
    set(suite_filter "${suite}.*")
  endif()
  set(name "${prefix}${suite}")
  string(APPEND content
         "add_test([==[${name}]==] [==[${executable}]==] [==[--gtest_filter=${suite_filter}]==])\n"
         "set_tests_properties([==[${name}]==] PROPERTIES WORKING_DIRECTORY [==[${working_directory}]==]"
         " LABELS [==[${label}]==] SKIP_REGULAR_EXPRESSION [==[\\[  PASSED  \\] 0 tests\\.]==]")
  if(timeout)
    string(APPEND content " TIMEOUT ${timeout}")
  endif()
  string(APPEND content ")\n")
endforeach()
file(WRITE "${output}.new" "${content}")
file(RENAME "${output}.new" "${output}")
