#include "stillslam/features/scale_pyramid.hpp"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

TEST(ScalePyramid, QuotaIsAGeometricSeriesSummingToTheFeatureCount) {
  const ScalePyramid pyramid(8, 1.2, 1000);
  const std::vector<int>& quota = pyramid.feature_quota();
  ASSERT_EQ(quota.size(), 8U);
  EXPECT_EQ(std::accumulate(quota.begin(), quota.end(), 0), 1000);
  // Level 0 gets N (1 - 1/s) / (1 - 1/s^8) = 217.4 -> 217 of 1000.
  EXPECT_EQ(quota[0], 217);
  for (std::size_t level = 1; level + 1 < quota.size(); ++level) {
    EXPECT_NEAR(quota[level], quota[level - 1] / 1.2, 1.0) << "level " << level;
  }
}

TEST(ScalePyramid, ScalesAndSigmasFollowTheScaleFactor) {
  const ScalePyramid pyramid(8, 1.2, 1000);
  for (int level = 0; level < 8; ++level) {
    EXPECT_NEAR(pyramid.scale(level), std::pow(1.2, level), 1e-12);
    EXPECT_NEAR(pyramid.sigma2(level), std::pow(1.44, level), 1e-12);
    EXPECT_NEAR(pyramid.inverse_sigma2(level) * pyramid.sigma2(level), 1.0, 1e-12);
  }
}

TEST(ScalePyramid, BuildsLevelsOfTheScaledSize) {
  const ScalePyramid pyramid(8, 1.2, 1000);
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(100));
  const std::vector<cv::Mat> levels = pyramid.build(grey);
  ASSERT_EQ(levels.size(), 8U);
  EXPECT_EQ(levels[0].data, grey.data);             // level 0 is shared, not copied
  EXPECT_EQ(levels[7].size(), cv::Size(179, 134));  // 640 / 1.2^7 = 178.6, 480 / 1.2^7 = 134.0
}

TEST(ScalePyramid, RejectsInvalidParameters) {
  EXPECT_THROW(ScalePyramid(0, 1.2, 1000), Error);
  EXPECT_THROW(ScalePyramid(8, 1.0, 1000), Error);
  EXPECT_THROW(ScalePyramid(8, 1.2, -1), Error);
  EXPECT_NO_THROW(ScalePyramid(1, 1.0, 500));
}

}  // namespace
}  // namespace stillslam
