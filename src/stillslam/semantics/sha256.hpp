#pragma once
// SHA-256 (FIPS 180-4) of a file, to tell a complete model download from a truncated or
// corrupted one: cv::dnn loads a truncated Darknet .weights file without complaint.
#include <filesystem>
#include <string>
#include <string_view>

namespace stillslam {

// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);

// Lower-case hex digest of the file's bytes; throws stillslam::Error naming the file when it
// cannot be read.
std::string sha256_hex_of_file(const std::filesystem::path& file);

}  // namespace stillslam
