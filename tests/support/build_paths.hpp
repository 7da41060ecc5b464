#pragma once
// Where the tests' files are: ../shared, the tests' own fixtures, the built CLI. Only
// build_paths.cpp is compiled with these absolute paths, so no other test's compile command or
// preprocessed text names the checkout or the build folder, and ccache reuses their objects in
// any clone (CI builds a fresh clone at a new path each time).
#include <filesystem>

namespace stillslam::test {

// $STILLSLAM_SHARED_DIR, else ../shared beside the project root.
[[nodiscard]] std::filesystem::path shared_dir();

// <checkout>/tests, where fixtures committed with the tests live.
[[nodiscard]] std::filesystem::path tests_dir();

// The `stillslam` executable of this build.
[[nodiscard]] std::filesystem::path cli_path();

}  // namespace stillslam::test
