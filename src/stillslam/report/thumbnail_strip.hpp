#pragma once
// report.html's strip of frame pictures (report/frame_thumbnails.hpp): each labelled with its
// frame index, timestamp and rejected keypoints, a click showing it larger (report.js).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace stillslam {

struct ThumbnailList {
  nlohmann::json pictures = nlohmann::json::array();  // thumbnails.json's entries present
  std::size_t missing = 0;  // entries whose picture is not in the run folder
};

// RUN_DIR/thumbnails.json, when the run wrote one. Throws Error naming it when it is malformed
// or names a file outside RUN_DIR/thumbnails/.
[[nodiscard]] std::optional<ThumbnailList> read_thumbnail_list(
    const std::filesystem::path& run_dir);

// The section's HTML; without pictures a note saying why.
[[nodiscard]] std::string thumbnail_section(const std::optional<ThumbnailList>& thumbnails);

}  // namespace stillslam
