#include "stillslam/features/quadtree_distribution.hpp"

#include <set>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

TEST(QuadtreeDistribution, KeepsEverythingWhenUnderTheTarget) {
  std::vector<cv::KeyPoint> keypoints = {{10, 10, 7, -1, 5.0F}, {50, 40, 7, -1, 1.0F}};
  const auto kept = distribute_quadtree(keypoints, {0, 0, 100, 100}, 5);
  EXPECT_EQ(kept.size(), 2U);
  EXPECT_TRUE(distribute_quadtree(keypoints, {0, 0, 100, 100}, 0).empty());
}

TEST(QuadtreeDistribution, SpreadsACrowdedClusterAndKeepsTheStrongestPerNode) {
  // 400 strong corners crowded in the top-left 20 x 20 px, 4 weak ones in the other quadrants.
  std::vector<cv::KeyPoint> keypoints;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      keypoints.emplace_back(static_cast<float>(x), static_cast<float>(y), 7.0F, -1.0F,
                             100.0F + static_cast<float>(x + y));
    }
  }
  const std::vector<cv::Point2f> lonely = {{150, 30}, {30, 150}, {150, 150}, {100, 170}};
  for (const cv::Point2f& p : lonely) {
    keypoints.emplace_back(p, 7.0F, -1.0F, 1.0F);
  }
  const auto kept = distribute_quadtree(keypoints, {0, 0, 200, 200}, 16);
  EXPECT_LE(kept.size(), 16U);
  EXPECT_GE(kept.size(), 12U);
  // Response-ranked selection would take only cluster corners; the quadtree keeps the loners.
  std::set<std::pair<float, float>> positions;
  for (const cv::KeyPoint& kp : kept) {
    positions.emplace(kp.pt.x, kp.pt.y);
  }
  for (const cv::Point2f& p : lonely) {
    EXPECT_TRUE(positions.count({p.x, p.y}) == 1) << p;
  }
  // The cluster's strongest corner (19, 19) wins its node.
  EXPECT_TRUE(positions.count({19.0F, 19.0F}) == 1);
}

TEST(QuadtreeDistribution, CoincidentCornersTerminate) {
  std::vector<cv::KeyPoint> keypoints(50, cv::KeyPoint(5.0F, 5.0F, 7.0F));
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    keypoints[i].response = static_cast<float>(i);
  }
  const auto kept = distribute_quadtree(keypoints, {0, 0, 64, 48}, 10);
  ASSERT_EQ(kept.size(), 1U);
  EXPECT_EQ(kept[0].response, 49.0F);
}

}  // namespace
}  // namespace stillslam
