#include "stillslam/mapping/keyframe_integration.hpp"

#include "stillslam/map/map_point.hpp"

namespace stillslam {

std::vector<MapPoint*> integrate_keyframe(KeyFrame& keyframe) {
  std::vector<MapPoint*> created;
  for (std::size_t i = 0; i < keyframe.size(); ++i) {
    MapPoint* point = keyframe.landmark(i);
    if (point == nullptr) {
      continue;
    }
    if (point->is_bad()) {
      keyframe.erase_landmark(i);
      continue;
    }
    if (!point->is_observed_by(&keyframe)) {
      point->add_observation(&keyframe, i);
      point->update_normal_and_depth();
      point->compute_distinctive_descriptor();
    } else if (point->index_in(&keyframe) == i && point->first_keyframe_id() == keyframe.id()) {
      created.push_back(point);
    } else {
      keyframe.erase_landmark(i);  // matched twice in this keyframe: keep the first match
    }
  }
  keyframe.update_connections();
  return created;
}

}  // namespace stillslam
