#include "stillslam/map/atlas.hpp"

#include <algorithm>
#include <stdexcept>

namespace stillslam {

Atlas::Atlas() : stretches_{{0, 0}}, merged_into_{0} {}

MapIndex Atlas::start_map(std::uint64_t first_keyframe_id) {
  const std::lock_guard lock(mutex_);
  const auto map = static_cast<MapIndex>(merged_into_.size());
  merged_into_.push_back(map);
  stretches_.push_back({first_keyframe_id, map});
  return map;
}

void Atlas::activate(MapIndex map, std::uint64_t first_keyframe_id) {
  const std::lock_guard lock(mutex_);
  if (map >= merged_into_.size()) {
    throw std::logic_error("Atlas::activate: no such map");
  }
  if (representative(stretches_.back().map) != representative(map)) {
    stretches_.push_back({first_keyframe_id, map});
  }
}

void Atlas::merge(MapIndex kept, MapIndex absorbed) {
  const std::lock_guard lock(mutex_);
  if (kept >= merged_into_.size() || absorbed >= merged_into_.size()) {
    throw std::logic_error("Atlas::merge: no such map");
  }
  const MapIndex root_kept = representative(kept);
  const MapIndex root_absorbed = representative(absorbed);
  if (root_kept != root_absorbed) {
    merged_into_[root_absorbed] = root_kept;
    ++merges_;
  }
}

MapIndex Atlas::representative(MapIndex map) const {
  while (merged_into_[map] != map) {
    map = merged_into_[map];
  }
  return map;
}

MapIndex Atlas::map_of(const KeyFrame& keyframe) const {
  const std::lock_guard lock(mutex_);
  // The last stretch that starts at or before the keyframe's id.
  const auto after = std::upper_bound(
      stretches_.begin(), stretches_.end(), keyframe.id(),
      [](std::uint64_t id, const Stretch& stretch) { return id < stretch.first_keyframe_id; });
  return representative(std::prev(after)->map);
}

MapIndex Atlas::active_map() const {
  const std::lock_guard lock(mutex_);
  return representative(stretches_.back().map);
}

std::size_t Atlas::map_count() const {
  const std::lock_guard lock(mutex_);
  std::size_t separate = 0;
  for (MapIndex map = 0; map < merged_into_.size(); ++map) {
    separate += merged_into_[map] == map ? 1 : 0;
  }
  return separate;
}

int Atlas::merges() const {
  const std::lock_guard lock(mutex_);
  return merges_;
}

}  // namespace stillslam
