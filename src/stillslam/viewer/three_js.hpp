#pragma once
// three.js for the viewer's page and report.html: Debian's libjs-three (r111), never a CDN, so
// both work offline.
#include <filesystem>
#include <string>

namespace stillslam {

[[nodiscard]] std::filesystem::path three_js_file();

// Its bytes; throws Error naming the file when libjs-three is not installed.
[[nodiscard]] std::string read_three_js();

}  // namespace stillslam
