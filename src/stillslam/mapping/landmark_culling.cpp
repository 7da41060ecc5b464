#include "stillslam/mapping/landmark_culling.hpp"

namespace stillslam {

int cull_moved_landmarks(Map& map, KeyFrame& keyframe, const MappingSettings& settings) {
  if (settings.moved_after_rejections <= 0) {
    return 0;
  }
  std::vector<KeyFrame*> window = keyframe.covisibles();
  window.push_back(&keyframe);
  int culled = 0;
  for (KeyFrame* member : window) {
    for (MapPoint* point : member->landmarks()) {
      if (point != nullptr && !point->is_bad() &&
          point->consecutive_rejections() >= settings.moved_after_rejections) {
        point->set_bad();
        map.erase_point(point);
        ++culled;
      }
    }
  }
  return culled;
}

int RecentLandmarks::cull(Map& map, std::uint64_t current_keyframe_id,
                          const MappingSettings& settings) {
  int culled = 0;
  for (auto it = points_.begin(); it != points_.end();) {
    MapPoint* point = *it;
    const std::uint64_t age = current_keyframe_id - point->first_keyframe_id();
    if (point->is_bad()) {
      it = points_.erase(it);
      continue;
    }
    if (point->found_ratio() < settings.min_found_ratio ||
        (age >= 2 && point->observation_count() <= settings.min_observations)) {
      point->set_bad();
      map.erase_point(point);
      ++culled;
      it = points_.erase(it);
    } else if (age >= 3) {
      it = points_.erase(it);  // survived its probation
    } else {
      ++it;
    }
  }
  return culled;
}

}  // namespace stillslam
