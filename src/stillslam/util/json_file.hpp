#pragma once
// JSON files that stillslam wrote earlier (stats.json, metrics.json) or that a user wrote (a
// benchmark's job list), read with an error naming the file when it is missing or malformed.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace stillslam {

// Throws Error naming `file` when it cannot be opened or is not valid JSON.
[[nodiscard]] nlohmann::json read_json_file(const std::filesystem::path& file);

}  // namespace stillslam
