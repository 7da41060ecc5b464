#pragma once
// Global bundle adjustment of the whole map (ORB-SLAM2's GlobalBundleAdjustemnt): every
// keyframe and landmark moves except the first keyframe, which fixes the gauge. Used after a
// loop is closed and, when asked, once more at the end of a run. The caller holds the map's
// write lock.
#include "stillslam/map/map.hpp"
#include "stillslam/optimize/bundle_adjuster.hpp"

namespace stillslam {

struct GlobalBundleAdjustmentReport {
  std::size_t keyframes = 0;
  std::size_t points = 0;
  std::size_t observations = 0;
  std::size_t outliers = 0;  // observations failing the final chi-square / depth test
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

GlobalBundleAdjustmentReport adjust_whole_map(Map& map, const BundleAdjustmentOptions& options);

}  // namespace stillslam
