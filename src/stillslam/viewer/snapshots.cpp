#include "stillslam/viewer/snapshots.hpp"

#include "stillslam/io/map_files.hpp"

namespace stillslam {

nlohmann::json pose_json_or_null(const std::optional<SE3>& pose) {
  return pose ? pose_json(*pose) : nlohmann::json(nullptr);
}

nlohmann::json positions_json(const std::vector<Eigen::Vector3f>& positions) {
  nlohmann::json flat = nlohmann::json::array();
  for (const Eigen::Vector3f& p : positions) {
    flat.push_back(p.x());
    flat.push_back(p.y());
    flat.push_back(p.z());
  }
  return flat;
}

nlohmann::json frame_snapshot_json(const FrameSnapshot& frame) {
  nlohmann::json json = frame.record;
  json["pose"] = pose_json_or_null(frame.pose);
  json["fps"] = frame.frames_per_second;
  json["image"] = !frame.colour.empty();
  nlohmann::json skipped = nlohmann::json::array();
  for (const std::vector<StageTime>& stage_times : frame.skipped_stage_times) {
    skipped.push_back(stage_times_json(stage_times));
  }
  json["skipped_timings_ms"] = std::move(skipped);
  if (frame.rejection) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const cv::Rect2f& box : frame.rejection->boxes) {
      boxes.push_back({box.x, box.y, box.width, box.height});
    }
    json["boxes"] = std::move(boxes);
    json["kept_keypoints"] = frame.rejection->kept.size();
  }
  return json;
}

nlohmann::json map_snapshot_json(const MapSnapshot& map) {
  nlohmann::json json = map_view_json(map.map);
  json["frame_index"] = map.frame_index;
  json["trajectory"] = positions_json(map.trajectory);
  json["counters"] = map.counters;
  return json;
}

}  // namespace stillslam
