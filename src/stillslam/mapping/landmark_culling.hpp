#pragma once
// Culling of recently created landmarks (ORB-SLAM2's MapPointCulling): a landmark must prove
// itself in the keyframes after its creation, or it was probably a wrong match — or, in a
// dynamic scene, something that moved. Points and lines are culled by the same rules.
#include <cstdint>
#include <list>

#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"

namespace stillslam {

// Culls the landmarks (both kinds) of `keyframe`'s local window (it and its covisibles) that
// tracking rejected in settings.moved_after_rejections consecutive frames. Caller holds the
// write lock.
int cull_moved_landmarks(Map& map, KeyFrame& keyframe, const MappingSettings& settings);

// Landmark: MapPoint or MapLine.
template <typename Landmark>
class RecentLandmarks {
 public:
  void add(Landmark* landmark) { landmarks_.push_back(landmark); }
  // Culls against `current_keyframe_id`; returns how many were marked bad. Write lock held.
  int cull(Map& map, std::uint64_t current_keyframe_id, const MappingSettings& settings);
  [[nodiscard]] std::size_t size() const { return landmarks_.size(); }
  void clear() { landmarks_.clear(); }

 private:
  std::list<Landmark*> landmarks_;
};

extern template class RecentLandmarks<MapPoint>;
extern template class RecentLandmarks<MapLine>;

}  // namespace stillslam
