#pragma once
// The maps of a multi-session run (ORB-SLAM3's Atlas, Campos et al. 2021, sec. VI): when a new
// session cannot relocalise into the loaded map it starts a map of its own, and a place
// recognition that links the two merges them. All maps share one object store (Map: one lock,
// one keyframe database, so place recognition looks across maps without knowing about them);
// the atlas says which map each keyframe belongs to. A keyframe belongs to the map that was
// active when it was made, so the atlas keeps, per stretch of keyframe ids, the map that was
// active, and merged maps as a union-find (the older map represents the merged one: its frame
// is the frame everything ends up in).
//
// Thread safety: tracking starts and activates maps while loop closing asks and merges (on the
// mapping thread in real time), so the atlas has its own mutex.
#include <cstdint>
#include <mutex>
#include <vector>

#include "stillslam/map/keyframe.hpp"

namespace stillslam {

using MapIndex = std::uint32_t;

class Atlas {
 public:
  Atlas();  // map 0 is active from keyframe id 0 on

  // A new map, active from keyframe `first_keyframe_id` on.
  MapIndex start_map(std::uint64_t first_keyframe_id);
  // Tracking relocalised into `map`: keyframes from `first_keyframe_id` on belong to it.
  void activate(MapIndex map, std::uint64_t first_keyframe_id);
  // `absorbed` becomes part of `kept` (after its keyframes were moved into kept's frame).
  void merge(MapIndex kept, MapIndex absorbed);

  [[nodiscard]] MapIndex map_of(const KeyFrame& keyframe) const;
  [[nodiscard]] MapIndex active_map() const;
  [[nodiscard]] bool same_map(const KeyFrame& a, const KeyFrame& b) const {
    return map_of(a) == map_of(b);
  }
  // Maps that are not part of another, i.e. separate maps left.
  [[nodiscard]] std::size_t map_count() const;
  [[nodiscard]] int merges() const;

 private:
  struct Stretch {
    std::uint64_t first_keyframe_id;
    MapIndex map;
  };

  [[nodiscard]] MapIndex representative(MapIndex map) const;  // the caller holds mutex_

  mutable std::mutex mutex_;
  std::vector<Stretch> stretches_;     // by first_keyframe_id
  std::vector<MapIndex> merged_into_;  // per map: itself, or the map it was merged into
  int merges_ = 0;
};

}  // namespace stillslam
