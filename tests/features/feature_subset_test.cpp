// select_features keeps exactly the flagged features, in order, with a grid that finds them.
#include "stillslam/features/feature_subset.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

TEST(SelectFeatures, KeepsTheFlaggedFeaturesWithTheirDescriptorsAndRebuildsTheGrid) {
  cv::Mat image(480, 640, CV_8U);
  cv::randu(image, 0, 255);
  cv::GaussianBlur(image, image, {5, 5}, 1.5);
  const OrbFeatures all = OrbExtractor().extract(image);
  ASSERT_GT(all.size(), 100U);
  std::vector<bool> keep(all.size());
  for (std::size_t i = 0; i < keep.size(); ++i) {
    keep[i] = i % 3 == 0;
  }
  const OrbFeatures kept = select_features(all, keep);
  ASSERT_EQ(kept.size(), (all.size() + 2) / 3);
  ASSERT_EQ(kept.descriptors.rows, static_cast<int>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const std::size_t i = 3 * k;
    EXPECT_EQ(kept.keypoints[k].pt, all.keypoints[i].pt);
    EXPECT_EQ(kept.undistorted[k], all.undistorted[i]);
    EXPECT_EQ(cv::norm(kept.descriptors.row(static_cast<int>(k)),
                       all.descriptors.row(static_cast<int>(i)), cv::NORM_HAMMING),
              0.0);
    const auto near =
        kept.grid.features_in_area(kept.undistorted[k].x, kept.undistorted[k].y, 1.0F);
    EXPECT_NE(std::find(near.begin(), near.end(), k), near.end());
  }
  EXPECT_EQ(kept.pyramid.levels(), all.pyramid.levels());
}

TEST(SelectFeatures, RejectsFlagsOfTheWrongLength) {
  const OrbFeatures none;
  EXPECT_THROW((void)select_features(none, std::vector<bool>(3, true)), Error);
}

}  // namespace
}  // namespace stillslam
