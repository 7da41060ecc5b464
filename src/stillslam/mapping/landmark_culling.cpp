#include "stillslam/mapping/landmark_culling.hpp"

namespace stillslam {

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
