#include "stillslam/tracking/keyframe_inserter.hpp"

#include <algorithm>

namespace stillslam {

MapPoint* create_landmark_from_depth(Map& map, KeyFrame& keyframe, std::size_t index) {
  const auto& features = keyframe.features();
  const double depth = keyframe.observations().depth[index];
  const Eigen::Vector2d pixel(features.undistorted[index].x, features.undistorted[index].y);
  const Eigen::Vector3d in_camera = keyframe.rig().camera.unproject(pixel, depth);
  MapPoint* point =
      map.create_point(keyframe.pose_inverse() * in_camera, &keyframe, keyframe.frame_id());
  point->add_observation(&keyframe, index);
  keyframe.set_landmark(index, point);
  point->compute_distinctive_descriptor();
  point->update_normal_and_depth();
  return point;
}

int add_lines_from_depth(Map& map, KeyFrame& keyframe, Frame& frame) {
  const LineObservations& lines = keyframe.observations().lines;
  int created = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // Tracking has dropped its temporary lines by now: a landmark here is a map line.
    if (keyframe.line_landmark(i) != nullptr || !lines.from_depth[i]) {
      continue;
    }
    const SE3& pose_wc = keyframe.pose_inverse();
    MapLine* line =
        map.create_line({pose_wc * lines.from_depth[i]->start, pose_wc * lines.from_depth[i]->end},
                        &keyframe, keyframe.frame_id());
    line->add_observation(&keyframe, i);
    keyframe.set_line_landmark(i, line);
    line->compute_distinctive_descriptor();
    frame.line_landmarks[i] = line;
    ++created;
  }
  return created;
}

KeyframeInsertion insert_initial_keyframe(Map& map, Frame& frame) {
  KeyframeInsertion insertion;
  frame.clear_landmarks();
  insertion.keyframe = map.create_keyframe(frame);
  insertion.keyframe->set_anchors_map(true);  // the first keyframe of a map (map/atlas.hpp)
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.observations().has_depth(i)) {
      frame.landmarks[i] = create_landmark_from_depth(map, *insertion.keyframe, i);
      ++insertion.new_points;
    }
  }
  frame.reference_keyframe = insertion.keyframe;
  return insertion;
}

KeyframeInsertion insert_keyframe(Map& map, Frame& frame, int close_points) {
  KeyframeInsertion insertion;
  // Temporary points (no keyframe observation) do not belong in the keyframe.
  for (auto& point : frame.landmarks) {
    if (point != nullptr && point->observation_count() == 0) {
      point = nullptr;
    }
  }
  KeyFrame* keyframe = map.create_keyframe(frame);
  insertion.keyframe = keyframe;
  frame.reference_keyframe = keyframe;
  if (!frame.rig().has_depth()) {
    return insertion;
  }
  std::vector<std::pair<float, std::size_t>> by_depth;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.observations().has_depth(i)) {
      by_depth.emplace_back(frame.observations().depth[i], i);
    }
  }
  std::sort(by_depth.begin(), by_depth.end());
  int points = 0;
  for (const auto& [depth, i] : by_depth) {
    if (frame.landmarks[i] == nullptr) {
      frame.landmarks[i] = create_landmark_from_depth(map, *keyframe, i);
      ++insertion.new_points;
    }
    ++points;
    if (depth > frame.rig().close_depth && points > close_points) {
      break;
    }
  }
  return insertion;
}

}  // namespace stillslam
