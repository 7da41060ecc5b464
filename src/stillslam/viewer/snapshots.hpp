#pragma once
// What the running system hands the viewer: a frame snapshot after every tracked frame and a
// map snapshot now and then (snapshot_publisher.hpp). Plain values the server thread may keep
// after the tracker moved on; images are shared cv::Mats nobody writes again.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "stillslam/interface/map_view.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/system/run_statistics.hpp"

namespace stillslam {

struct FrameSnapshot {
  nlohmann::json record;           // the frame as stats.json records it (frame_record_json)
  std::optional<SE3> pose;         // T_world_camera
  double frames_per_second = 0.0;  // over the last second of the run
  cv::Mat colour;                  // the frame as the tracker got it
  std::optional<KeypointRejection> rejection;
  // The stage times of the frames tracked since the previous snapshot and not published
  // (Viewer.framesPerSecond), oldest first: the page's timing strip still shows every frame.
  std::vector<std::vector<StageTime>> skipped_stage_times;
};

struct MapSnapshot {
  std::uint64_t frame_index = 0;  // the frame after which it was taken
  MapView map;
  std::vector<Eigen::Vector3f> trajectory;  // camera centres of the frames tracked so far
  std::map<std::string, double> counters;   // the tracker's totals (keyframes, loops, ...)
};

// The page's JSON for each (the same for a live run and a finished one).
[[nodiscard]] nlohmann::json frame_snapshot_json(const FrameSnapshot& frame);
[[nodiscard]] nlohmann::json map_snapshot_json(const MapSnapshot& map);
[[nodiscard]] nlohmann::json pose_json_or_null(const std::optional<SE3>& pose);
[[nodiscard]] nlohmann::json positions_json(const std::vector<Eigen::Vector3f>& positions);

}  // namespace stillslam
