#pragma once
// Local bundle adjustment around a keyframe (ORB-SLAM2's LocalBundleAdjustment): the keyframe
// and its covisibles move, keyframes that only see their landmarks hold still, then outlier
// observations are removed from the map. The problem is copied out under the read lock, solved
// without any lock (tracking goes on), and written back under the write lock.
#include <atomic>

#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"

namespace stillslam {

struct LocalBundleAdjustmentReport {
  std::size_t keyframes = 0;
  std::size_t fixed_keyframes = 0;
  std::size_t points = 0;
  std::size_t observations = 0;
  std::size_t outliers_removed = 0;
  bool aborted = false;
};

// What keypoint `index` of `keyframe` measured, as a bundle-adjustment observation.
BundleObservation bundle_observation(const KeyFrame& keyframe, std::size_t index,
                                     std::size_t keyframe_index, std::size_t point_index);

LocalBundleAdjustmentReport adjust_local_window(Map& map, KeyFrame& keyframe,
                                                const MappingSettings& settings,
                                                const std::atomic<bool>* stop_flag);

}  // namespace stillslam
