// The RGB-D / stereo start rule (tracking/map_initializer): depth keypoints alone as in
// ORB-SLAM2, and with lines enabled the segments with a 3-D fit counted as points_per_line
// points each.
#include <gtest/gtest.h>

#include "stillslam/tracking/map_initializer.hpp"

namespace stillslam {
namespace {

TEST(EnoughDepthStructure, PointsAloneNeedTheMinimum) {
  const DepthInitializerSettings settings;  // 500 points, a line = 4/3 point
  EXPECT_TRUE(enough_depth_structure(500, 0, settings, false));
  EXPECT_FALSE(enough_depth_structure(499, 0, settings, false));
  EXPECT_TRUE(enough_depth_structure(500, 0, settings, true));
}

TEST(EnoughDepthStructure, LinesCountOnlyWhenEnabled) {
  const DepthInitializerSettings settings;
  // 397 + 78 * 4/3 = 501 >= 500; 397 + 77 * 4/3 = 499.7 < 500.
  EXPECT_FALSE(enough_depth_structure(397, 78, settings, false));
  EXPECT_TRUE(enough_depth_structure(397, 78, settings, true));
  EXPECT_FALSE(enough_depth_structure(397, 77, settings, true));
}

TEST(EnoughDepthStructure, NoWeightMeansLinesNeverCount) {
  DepthInitializerSettings settings;
  settings.points_per_line = 0.0;
  EXPECT_FALSE(enough_depth_structure(499, 1000, settings, true));
  EXPECT_TRUE(enough_depth_structure(500, 0, settings, true));
}

}  // namespace
}  // namespace stillslam
