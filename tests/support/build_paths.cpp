#include "support/build_paths.hpp"

#include <cstdlib>

namespace stillslam::test {

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("STILLSLAM_SHARED_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return STILLSLAM_SHARED_DIR_DEFAULT;
}

std::filesystem::path tests_dir() {
  return STILLSLAM_TESTS_DIR;
}

std::filesystem::path cli_path() {
  return STILLSLAM_CLI_PATH;
}

}  // namespace stillslam::test
