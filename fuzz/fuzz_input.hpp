#pragma once
// Helpers shared by the fuzz targets. Most parsers take a path (they are given files by the
// user), so the input is written to a file first: one folder per process, in /dev/shm when it
// exists (memory, not disk, at tens of thousands of executions a second), reused for every
// input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "stillslam/util/error.hpp"

namespace stillslam::fuzz {

inline const std::filesystem::path& work_folder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path shm("/dev/shm");
    const auto base =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    auto path = base / ("stillslam-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

// Writes `bytes` to `relative` inside the work folder (creating its folders) and returns the
// path.
inline std::filesystem::path write_input(const std::filesystem::path& relative,
                                         std::string_view bytes) {
  const auto path = work_folder() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse`; a stillslam::Error is the parser rejecting bad input, which is its job. Any other
// exception escapes to libFuzzer and is reported as a finding: the parsers promise Error.
template <typename Parse>
void expect_error_or_success(Parse&& parse) {
  try {
    parse();
  } catch (const Error&) {
  }
}

}  // namespace stillslam::fuzz
