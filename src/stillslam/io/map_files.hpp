#pragma once
// The map a run leaves behind: map.json (landmarks, keyframe poses, covisibility edges) for the
// viewer and tools, and map.ply (the landmarks as a point cloud) for any 3-D program.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "stillslam/interface/map_view.hpp"

namespace stillslam {

struct MapFiles {
  static constexpr const char* json = "map.json";
  static constexpr const char* ply = "map.ply";
};

// [tx, ty, tz, qx, qy, qz, qw] of a camera-to-world pose, as TUM files order them.
[[nodiscard]] nlohmann::json pose_json(const SE3& pose);

// {"landmarks": [[x, y, z], ...], "keyframes": [{"id", "timestamp", "pose": [tx, ty, tz, qx, qy,
// qz, qw]}], "covisibility": [[id, id, weight], ...]}: poses camera-to-world as in TUM files.
[[nodiscard]] nlohmann::json map_view_json(const MapView& view);
// Throws Error naming `source` when the JSON does not have that shape.
[[nodiscard]] MapView map_view_from_json(const nlohmann::json& json,
                                         const std::filesystem::path& source);

// Writes OUT_DIR/map.json and OUT_DIR/map.ply (ASCII), each atomically.
void write_map_files(const std::filesystem::path& out_dir, const MapView& view);
// Reads OUT_DIR/map.json; throws Error naming it when missing or malformed.
[[nodiscard]] MapView read_map_json(const std::filesystem::path& file);

}  // namespace stillslam
