#pragma once
// The checkout this library was built from, where the committed vocabulary and the models'
// download cache are found when no path is given.
#include <filesystem>

namespace stillslam {

// The repository root at build time. Only source_tree.cpp is compiled with it, so no other file's
// compile command or preprocessed text names the checkout, and ccache reuses their objects in any
// clone (CI builds a fresh clone at a new path each time).
[[nodiscard]] std::filesystem::path source_tree_dir();

}  // namespace stillslam
