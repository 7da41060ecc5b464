#pragma once
// YPL-SLAM §3.3: whether a potentially dynamic region (a chair, a book) is moving now, from how
// many of its keypoints violate the epipolar constraint.
#include "stillslam/dynamics/dynamics_settings.hpp"

namespace stillslam {

// Eq. 4: T = 1 / (1 + e^{-(N_m + 1) / N_a}), N_m the region's epipolar outliers among its N_a
// keypoints (N_a > 0).
[[nodiscard]] double potential_region_score(int outliers, int points);

enum class RegionState { unknown, still, moving };

// The region is moving when T exceeds the threshold; unknown with fewer than min_points.
[[nodiscard]] RegionState potential_region_state(int outliers, int points,
                                                 const RegionStateSettings& settings);

}  // namespace stillslam
