#include "stillslam/viewer/recorded_run.hpp"

#include <thread>

#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/system/run_outputs.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"
#include "stillslam/viewer/live_content.hpp"
#include "stillslam/viewer/run_scene.hpp"

namespace stillslam {

RecordedRun::RecordedRun(const std::filesystem::path& run_dir)
    : title_(std::filesystem::absolute(run_dir).filename().string()) {
  const auto stats_file = run_dir / RunFiles::stats;
  const nlohmann::json stats = read_json_file(stats_file);
  if (!stats.contains("frames") || !stats["frames"].is_array()) {
    throw Error(stats_file, "has no \"frames\" list: not a stats.json of stillslam run");
  }
  frames_ = stats["frames"];
  for (const auto& frame : frames_) {
    if (!frame.is_object() || !frame.contains("timestamp") || !frame["timestamp"].is_number()) {
      throw Error(stats_file, "a frame without a numeric \"timestamp\"");
    }
  }
  const Trajectory trajectory = read_tum_trajectory(run_dir / RunFiles::trajectory);
  for (const StampedPose& pose : trajectory) {
    poses_.emplace(pose.timestamp, pose.pose);
  }
  RunScene scene = read_run_scene(run_dir, trajectory);
  map_ = std::move(scene.map);
  ground_truth_ = std::move(scene.ground_truth);
  map_["frame_index"] = frames_.empty() ? 0 : frames_.back().value("index", 0);
  map_["counters"] = stats.contains("summary") && stats["summary"].contains("tracker")
                         ? stats["summary"]["tracker"]
                         : nlohmann::json::object();
}

nlohmann::json RecordedRun::info() const {
  return {{"mode", "recorded"},
          {"title", title_},
          {"frames", frames_.size()},
          {"images", false},
          {"finished", true}};
}

std::optional<nlohmann::json> RecordedRun::frame(std::optional<std::size_t> index) const {
  const std::size_t at = index.value_or(frames_.empty() ? 0 : frames_.size() - 1);
  if (at >= frames_.size()) {
    return std::nullopt;
  }
  nlohmann::json frame = frames_[at];
  // trajectory.txt rounds timestamps (TUM format): the pose within 0.1 ms of the frame's.
  const double timestamp = frame["timestamp"].get<double>();
  std::optional<SE3> pose;
  for (auto it = poses_.lower_bound(timestamp - 1e-4);
       it != poses_.end() && it->first <= timestamp + 1e-4; ++it) {
    pose = it->second;
  }
  frame["pose"] = pose_json_or_null(pose);
  frame["image"] = false;
  return frame;
}

SnapshotVersions RecordedRun::wait_for_change(const SnapshotVersions& seen,
                                              std::chrono::milliseconds timeout) const {
  const SnapshotVersions now{0, 0, true};
  if (!(now == seen)) {
    return now;
  }
  std::this_thread::sleep_for(timeout);
  return now;
}

}  // namespace stillslam
