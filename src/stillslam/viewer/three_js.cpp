#include "stillslam/viewer/three_js.hpp"

#include "stillslam/util/byte_io.hpp"

namespace stillslam {

std::filesystem::path three_js_file() {
  return "/usr/share/javascript/three/three.min.js";
}

std::string read_three_js() {
  return read_file_bytes(three_js_file(), "three.js (install Debian's libjs-three)");
}

}  // namespace stillslam
