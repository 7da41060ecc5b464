#pragma once
// The local-mapping stage: a thin orchestrator over keyframe integration, recent-landmark
// culling, triangulation, neighbour fusion, local bundle adjustment and keyframe culling.
// One call handles one keyframe; the system runs it inline (deterministic mode) or on the
// mapping thread.
#include <atomic>
#include <functional>

#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/landmark_culling.hpp"
#include "stillslam/mapping/mapping_settings.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {

struct MappingReport {
  std::size_t new_landmarks = 0;
  int culled_landmarks = 0;
  int fused = 0;
  std::size_t culled_keyframes = 0;
  bool bundle_adjusted = false;
  bool bundle_adjustment_aborted = false;
};

class LocalMapper {
 public:
  LocalMapper(Map& map, KeyframeDatabase& database, MappingSettings settings);

  // `more_waiting` says whether another keyframe is queued: then fusion and bundle adjustment
  // are left for that one, as in ORB-SLAM2. `stop_flag` aborts a running bundle adjustment.
  MappingReport process(KeyFrame& keyframe, const std::function<bool()>& more_waiting,
                        const std::atomic<bool>* stop_flag);

 private:
  Map& map_;
  KeyframeDatabase& database_;
  MappingSettings settings_;
  LandmarkMatcher triangulation_matcher_;
  LandmarkMatcher fusion_matcher_;
  RecentLandmarks<MapPoint> recent_;
  RecentLandmarks<MapLine> recent_lines_;
};

}  // namespace stillslam
