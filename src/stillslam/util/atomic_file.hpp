#pragma once
// Outputs are written atomically: a reader never sees a half-written trajectory or JSON.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

#include <opencv2/core.hpp>

namespace stillslam {

// Writes `content` to a temporary file beside `path`, flushes it, then renames it over `path`.
// Throws stillslam::Error naming `path` when any step fails; the temporary is removed on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Streams into the temporary file through `writer`, then renames as above.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& writer);

// Encodes `image` as PNG and writes it atomically; throws Error naming `path` on failure.
void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace stillslam
