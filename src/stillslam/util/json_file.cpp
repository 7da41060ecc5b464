#include "stillslam/util/json_file.hpp"

#include <fstream>
#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {

nlohmann::json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw Error(file, "cannot open");
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    throw Error(file, std::string("not valid JSON: ") + error.what());
  }
}

}  // namespace stillslam
