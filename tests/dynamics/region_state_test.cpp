// YPL-SLAM eq. 4: the potential-dynamic region score and the state it gives.
#include "stillslam/dynamics/region_state.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

TEST(PotentialRegionScore, IsTheSigmoidOfOutliersPlusOneOverPoints) {
  EXPECT_NEAR(potential_region_score(0, 10), 1.0 / (1.0 + std::exp(-0.1)), 1e-12);
  EXPECT_NEAR(potential_region_score(9, 10), 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(potential_region_score(3, 20), 1.0 / (1.0 + std::exp(-0.2)), 1e-12);
  // More outliers among the same points: a higher score.
  EXPECT_LT(potential_region_score(2, 20), potential_region_score(8, 20));
}

TEST(PotentialRegionState, MovingAboveTheThresholdStillBelowUnknownWithFewPoints) {
  RegionStateSettings settings;
  settings.moving_threshold = 0.6;  // (N_m + 1) / N_a > ln(1.5) = 0.405
  settings.min_points = 5;
  EXPECT_EQ(potential_region_state(1, 20, settings), RegionState::still);   // 0.10 -> 0.525
  EXPECT_EQ(potential_region_state(7, 20, settings), RegionState::still);   // 0.40 -> 0.599
  EXPECT_EQ(potential_region_state(8, 20, settings), RegionState::moving);  // 0.45 -> 0.611
  EXPECT_EQ(potential_region_state(4, 4, settings), RegionState::unknown);
  EXPECT_EQ(potential_region_state(0, 0, settings), RegionState::unknown);
}

}  // namespace
}  // namespace stillslam
