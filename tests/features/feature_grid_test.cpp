// The frame's bucket grid: features are found near a pixel, and points outside the bounds (even
// absurdly far ones, as a corrupt map file can hold) are left out rather than overflowing.
#include "stillslam/features/feature_grid.hpp"

#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

TEST(FeatureGrid, FindsFeaturesNearAPixelAndLeavesOutThoseOutsideItsBounds) {
  const ImageBounds bounds{0.0F, 640.0F, 0.0F, 480.0F};
  const std::vector<cv::Point2f> points{
      {100.0F, 100.0F}, {105.0F, 102.0F},   {500.0F, 400.0F},
      {-5.0F, 10.0F},   {7.1e20F, 3.0e20F}, {-std::numeric_limits<float>::max(), 50.0F}};
  const std::vector<int> octaves(points.size(), 0);
  const FeatureGrid grid(bounds, points, octaves);
  EXPECT_EQ(grid.features_in_area(102.0F, 101.0F, 10.0F, 0, 7), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(grid.features_in_area(500.0F, 400.0F, 3.0F, 0, 7), (std::vector<std::size_t>{2}));
  EXPECT_TRUE(grid.features_in_area(0.0F, 10.0F, 4.0F, 0, 7).empty());
}

}  // namespace
}  // namespace stillslam
