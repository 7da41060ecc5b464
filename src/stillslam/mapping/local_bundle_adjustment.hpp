#pragma once
// Local bundle adjustment around a keyframe (ORB-SLAM2's LocalBundleAdjustment): the keyframe
// and its covisibles move, keyframes that only see their landmarks hold still, then outlier
// observations are removed from the map. Both landmark kinds take part (points, and lines when
// Lines.enabled: YPL-SLAM section 3.5), each observation weighted by its keyframe's lambda
// (eqs 11-12). The problem is copied out under the read lock, solved without any lock (tracking
// goes on), and written back under the write lock.
#include <atomic>
#include <optional>
#include <unordered_map>

#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"

namespace stillslam {

struct LocalBundleAdjustmentReport {
  std::size_t keyframes = 0;
  std::size_t fixed_keyframes = 0;
  std::size_t points = 0;
  std::size_t lines = 0;
  std::size_t observations = 0;  // of both kinds
  std::size_t outliers_removed = 0;
  bool aborted = false;
};

// What keypoint `index` of `keyframe` measured, as a bundle-adjustment observation (weighted by
// the keyframe's lambda_p).
BundleObservation bundle_observation(const KeyFrame& keyframe, std::size_t index,
                                     std::size_t keyframe_index, std::size_t point_index);
// What segment `index` of `keyframe` measured, weighted by the keyframe's lambda_l; nullopt
// when that weight is 0 (no line has been matched yet, so lines have no say).
std::optional<BundleLineObservation> bundle_observation(const KeyFrame& keyframe, std::size_t index,
                                                        std::size_t keyframe_index,
                                                        const MapLine* /*kind*/,
                                                        std::size_t line_index);

// The problem's entry for a landmark, and its observations by the keyframes in
// `keyframe_index` (not bad), appended to `problem`; `owners` gets one (keyframe, landmark) per
// observation when not null. One template for both kinds.
template <typename Landmark>
void add_landmark_to_problem(Landmark* landmark,
                             const std::unordered_map<const KeyFrame*, std::size_t>& keyframe_index,
                             BundleProblem& problem,
                             std::vector<std::pair<KeyFrame*, Landmark*>>* owners);

// A solved landmark into the map: a point's position (and its normal and depth range), a line's
// Plücker line with its endpoints re-fitted onto it.
void apply_solution(MapPoint& point, const BundlePoint& solved);
void apply_solution(MapLine& line, const BundleLine& solved);

LocalBundleAdjustmentReport adjust_local_window(Map& map, KeyFrame& keyframe,
                                                const MappingSettings& settings,
                                                const std::atomic<bool>* stop_flag);

}  // namespace stillslam
