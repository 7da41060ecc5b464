#pragma once
// One exception type for every user-facing failure: it names the file (or settings key)
// and the problem, so the CLI can print it and exit non-zero instead of crashing.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace stillslam {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  Error(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem) {}
};

}  // namespace stillslam
