#pragma once
// Locates ../shared (read-only data, models, reference answers). Tests that need it call
// STILLSLAM_REQUIRE_SHARED(relative) and are skipped with a clear message when it is absent.
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "support/build_paths.hpp"

namespace stillslam::test {

inline std::optional<std::filesystem::path> shared_path(const std::string& relative) {
  const auto path = shared_dir() / relative;
  if (std::filesystem::exists(path)) {
    return path;
  }
  return std::nullopt;
}

// When $STILLSLAM_SHARED_SKIPS_FILE names a file, appends "EXECUTABLE<TAB>SUITE<TAB>TEST" to it for
// the running test, which is about to skip for lack of ../shared. scripts/test.sh runs the suite
// as a fresh clone sees it (../shared hidden) and then reruns exactly these tests with it: every
// test runs once, with its full work, and nothing that ran without ../shared runs again.
inline void record_skip_for_lack_of_shared() {
  const char* file = std::getenv("STILLSLAM_SHARED_SKIPS_FILE");
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  if (file == nullptr || *file == '\0' || test == nullptr) {
    return;
  }
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::string line =
      executable.string() + "\t" + test->test_suite_name() + "\t" + test->name() + "\n";
  // One write to an O_APPEND file: lines from the two tests ctest runs at once never interleave.
  const int fd = ::open(file, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const bool written =
      fd >= 0 && ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  if (fd >= 0) {
    ::close(fd);
  }
  // A skip that is not recorded would never be rerun with ../shared: that must not pass quietly.
  if (!written) {
    ADD_FAILURE() << "cannot append to STILLSLAM_SHARED_SKIPS_FILE " << file;
  }
}

}  // namespace stillslam::test

// Skips the current test when shared/<relative> is missing; otherwise yields its path.
#define STILLSLAM_REQUIRE_SHARED(var, relative)                                            \
  const auto var##_optional = ::stillslam::test::shared_path(relative);                    \
  if (!var##_optional) {                                                                   \
    ::stillslam::test::record_skip_for_lack_of_shared();                                   \
    GTEST_SKIP() << "skipped: " << (::stillslam::test::shared_dir() / (relative)).string() \
                 << " is absent (../shared is read-only data that CI provides)";           \
  }                                                                                        \
  const std::filesystem::path var = *var##_optional
