#include "stillslam/mapping/landmark_culling.hpp"

namespace stillslam {
namespace {

template <typename Landmark>
int cull_moved(Map& map, const std::vector<Landmark*>& landmarks, int after_rejections) {
  int culled = 0;
  for (Landmark* landmark : landmarks) {
    if (landmark != nullptr && !landmark->is_bad() &&
        landmark->consecutive_rejections() >= after_rejections) {
      landmark->set_bad();
      map.erase(landmark);
      ++culled;
    }
  }
  return culled;
}

}  // namespace

int cull_moved_landmarks(Map& map, KeyFrame& keyframe, const MappingSettings& settings) {
  if (settings.moved_after_rejections <= 0) {
    return 0;
  }
  std::vector<KeyFrame*> window = keyframe.covisibles();
  window.push_back(&keyframe);
  int culled = 0;
  for (KeyFrame* member : window) {
    culled += cull_moved(map, member->landmarks(), settings.moved_after_rejections) +
              cull_moved(map, member->line_landmarks(), settings.moved_after_rejections);
  }
  return culled;
}

template <typename Landmark>
int RecentLandmarks<Landmark>::cull(Map& map, std::uint64_t current_keyframe_id,
                                    const MappingSettings& settings) {
  int culled = 0;
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    Landmark* landmark = *it;
    const std::uint64_t age = current_keyframe_id - landmark->first_keyframe_id();
    if (landmark->is_bad()) {
      it = landmarks_.erase(it);
      continue;
    }
    if (landmark->found_ratio() < settings.min_found_ratio ||
        (age >= 2 && landmark->observation_count() <= settings.min_observations)) {
      landmark->set_bad();
      map.erase(landmark);
      ++culled;
      it = landmarks_.erase(it);
    } else if (age >= 3) {
      it = landmarks_.erase(it);  // survived its probation
    } else {
      ++it;
    }
  }
  return culled;
}

template class RecentLandmarks<MapPoint>;
template class RecentLandmarks<MapLine>;

}  // namespace stillslam
