#include "stillslam/util/opencv_yaml.hpp"

#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {

void check_yaml_for_opencv(const std::filesystem::path& file, std::string_view text) {
  std::size_t line = 0;
  while (!text.empty()) {
    ++line;
    const auto end = text.find('\n');
    const std::string_view current = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    // OpenCV takes any line starting with "---" as a document marker, "----" included.
    if (!current.starts_with("---")) {
      continue;
    }
    const auto rest = current.find_first_not_of(" \t\r", 3);
    if (rest != std::string_view::npos && current[rest] != '#') {
      throw Error(file, "line " + std::to_string(line) + ": '" +
                            std::string(current.substr(0, 40)) +
                            "' puts a value on a YAML document marker's line; write '---' "
                            "alone on its line");
    }
  }
}

}  // namespace stillslam
