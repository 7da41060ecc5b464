#include "stillslam/dynamics/region_state.hpp"

#include <cmath>

namespace stillslam {

double potential_region_score(int outliers, int points) {
  return 1.0 / (1.0 + std::exp(-(outliers + 1.0) / points));
}

RegionState potential_region_state(int outliers, int points, const RegionStateSettings& settings) {
  if (points < settings.min_points || points <= 0) {
    return RegionState::unknown;
  }
  return potential_region_score(outliers, points) > settings.moving_threshold ? RegionState::moving
                                                                              : RegionState::still;
}

}  // namespace stillslam
