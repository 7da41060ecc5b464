#pragma once
// The 80 COCO detection classes in the order every COCO-trained model here outputs them, and
// the names files that come with each model.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace stillslam {

// The 80 classes, 0-based, spelt as Darknet's coco.names spells them (what the shared models
// ship): "motorbike", "aeroplane", "sofa", "pottedplant", "diningtable", "tvmonitor".
std::span<const std::string_view> coco_class_names();

// Maps a user's or another model's spelling to the coco.names spelling: case-insensitive,
// and the Ultralytics/COCO-paper spellings ("tv", "motorcycle", "couch", "dining table",
// "potted plant", "airplane") are accepted. std::nullopt when it is no COCO class.
std::optional<std::string> canonical_coco_name(std::string_view name);

// The COCO index of a class name in any accepted spelling; std::nullopt when unknown.
std::optional<int> coco_class_id(std::string_view name);

// Reads a names file: one class a line, blank lines and trailing spaces/CR ignored.
// Throws stillslam::Error naming the file when it cannot be read or lists no class.
std::vector<std::string> load_class_names(const std::filesystem::path& file);

}  // namespace stillslam
