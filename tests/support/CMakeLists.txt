# Test and benchmark support: headers under tests/support, plus build_paths.cpp, the one file
# compiled with this checkout's and this build's absolute paths (see build_paths.hpp).
add_library(stillslam_test_support STATIC build_paths.cpp)
target_include_directories(stillslam_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(stillslam_test_support PUBLIC stillslam_sanitizers PRIVATE stillslam_warnings)
target_compile_definitions(stillslam_test_support PRIVATE
  STILLSLAM_SHARED_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/../shared"
  STILLSLAM_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  STILLSLAM_CLI_PATH="$<TARGET_FILE:stillslam_cli>")
