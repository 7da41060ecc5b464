#pragma once
// Locates ../shared (read-only data, models, reference answers). Tests that need it call
// STILLSLAM_REQUIRE_SHARED(relative) and are skipped with a clear message when it is absent.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace stillslam::test {

// $STILLSLAM_SHARED_DIR, else ../shared beside the project root.
inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("STILLSLAM_SHARED_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return STILLSLAM_SHARED_DIR_DEFAULT;
}

inline std::optional<std::filesystem::path> shared_path(const std::string& relative) {
  const auto path = shared_dir() / relative;
  if (std::filesystem::exists(path)) {
    return path;
  }
  return std::nullopt;
}

inline std::filesystem::path cli_path() {
  return STILLSLAM_CLI_PATH;
}

}  // namespace stillslam::test

// Skips the current test when shared/<relative> is missing; otherwise yields its path.
#define STILLSLAM_REQUIRE_SHARED(var, relative)                                            \
  const auto var##_optional = ::stillslam::test::shared_path(relative);                    \
  if (!var##_optional) {                                                                   \
    GTEST_SKIP() << "skipped: " << (::stillslam::test::shared_dir() / (relative)).string() \
                 << " is absent (../shared is read-only data that CI provides)";           \
  }                                                                                        \
  const std::filesystem::path var = *var##_optional
