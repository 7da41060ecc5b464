#pragma once
// The 3-D scene of a finished run as map_scene.js draws it: map.json's landmarks, keyframes and
// covisibility with trajectory.txt's camera centres ("trajectory"), and the ground truth's camera
// centres started at the estimate's first pose. `stillslam view` serves it, report.html embeds it.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

struct RunScene {
  nlohmann::json map;           // map_view_json + "trajectory": flat [x, y, z, ...]
  nlohmann::json ground_truth;  // flat [x, y, z, ...]; empty without groundtruth.txt
};

// `trajectory`: the run's trajectory.txt. Throws Error naming map.json when it is missing or
// malformed, and groundtruth.txt when that is malformed.
[[nodiscard]] RunScene read_run_scene(const std::filesystem::path& run_dir,
                                      const Trajectory& trajectory);

}  // namespace stillslam
