// The lightweight substation vSLAM's eq. 1 (adaptive m_th) and eq. 3 (dynamic frame).
#include "stillslam/dynamics/mobility_threshold.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

std::vector<double> points(int person, int chair, int background) {
  std::vector<double> mobility;
  mobility.insert(mobility.end(), static_cast<std::size_t>(person), 1.0);
  mobility.insert(mobility.end(), static_cast<std::size_t>(chair), 0.5);
  mobility.insert(mobility.end(), static_cast<std::size_t>(background), 0.0);
  return mobility;
}

int count(const std::vector<bool>& flags) {
  return static_cast<int>(std::count(flags.begin(), flags.end(), true));
}

TEST(MobilityThreshold, StartsAtAQuarterWhenEnoughStaticPointsRemain) {
  MobilitySettings settings;
  settings.min_static_points = 20;
  const MobilityDecision decision = decide_by_mobility(points(30, 60, 50), settings);
  EXPECT_DOUBLE_EQ(decision.threshold, 0.25);
  EXPECT_FALSE(decision.abandoned);
  EXPECT_EQ(count(decision.dynamic), 90);  // person (1) and chair (0.5) both exceed 0.25
  EXPECT_EQ(decision.static_points, 50);
}

TEST(MobilityThreshold, RisesByATenthUntilTheChairPointsAreStatic) {
  MobilitySettings settings;
  settings.min_static_points = 20;
  // 10 background points are too few: m_th climbs 0.25, 0.35, 0.45, then 0.55 >= 0.5 frees
  // the chair's 60 points.
  const MobilityDecision decision = decide_by_mobility(points(30, 60, 10), settings);
  EXPECT_NEAR(decision.threshold, 0.55, 1e-9);
  EXPECT_FALSE(decision.abandoned);
  EXPECT_EQ(count(decision.dynamic), 30);
  EXPECT_EQ(decision.static_points, 70);
}

TEST(MobilityThreshold, GivesUpAtOneWhenThePersonFillsTheFrame) {
  MobilitySettings settings;
  settings.min_static_points = 80;
  const MobilityDecision decision = decide_by_mobility(points(950, 0, 50), settings);
  EXPECT_TRUE(decision.abandoned);
  EXPECT_DOUBLE_EQ(decision.threshold, 1.0);
  EXPECT_EQ(count(decision.dynamic), 0);
}

TEST(DynamicFrame, NeedsMoreThanOnePointAboveOneHalf) {
  const MobilitySettings settings;
  EXPECT_FALSE(is_dynamic_frame(points(0, 40, 100), settings));  // 0.5 is not above 0.5
  EXPECT_FALSE(is_dynamic_frame(points(1, 0, 100), settings));
  EXPECT_TRUE(is_dynamic_frame(points(2, 0, 100), settings));
}

}  // namespace
}  // namespace stillslam
