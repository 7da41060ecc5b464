#include "stillslam/util/source_tree.hpp"

#ifndef STILLSLAM_SOURCE_DIR
#error "STILLSLAM_SOURCE_DIR must name the repository root (set in util/CMakeLists.txt)"
#endif

namespace stillslam {

std::filesystem::path source_tree_dir() {
  return STILLSLAM_SOURCE_DIR;
}

}  // namespace stillslam
