// What of a keyframe's depth may enter the dense map: nothing under its dynamic mask grown by
// Dense.maskDilation, nothing beyond Dense.maxDepth, everything else as it was.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stillslam/dense/dense_frame.hpp"

namespace stillslam {
namespace {

TEST(StaticDepth, RemovesTheGrownMaskAndFarDepthAndKeepsTheRest) {
  cv::Mat depth(60, 80, CV_32FC1, cv::Scalar(2.0F));
  depth(cv::Rect(0, 0, 10, 60)).setTo(6.0F);  // beyond the range
  cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(40, 20, 10, 10)).setTo(255);
  DenseSettings settings;
  settings.max_depth = 4.0;
  settings.mask_dilation_px = 3;

  const cv::Mat kept = static_depth(depth, mask, settings);
  EXPECT_EQ(kept.at<float>(30, 5), 0.0F);   // far
  EXPECT_EQ(kept.at<float>(25, 45), 0.0F);  // under the mask
  EXPECT_EQ(kept.at<float>(25, 37), 0.0F);  // within 3 px of it
  EXPECT_EQ(kept.at<float>(25, 36), 2.0F);  // 4 px away
  EXPECT_EQ(kept.at<float>(50, 70), 2.0F);
  EXPECT_EQ(depth.at<float>(25, 45), 2.0F);  // the input is left alone
  // The removed area is the mask dilated by a 7 x 7 ellipse plus the far columns.
  const int removed = static_cast<int>(kept.total()) - cv::countNonZero(kept);
  cv::Mat grown;
  cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  EXPECT_EQ(removed, cv::countNonZero(grown) + 10 * 60);
}

TEST(StaticDepth, WithoutAMaskOnlyTheRangeApplies) {
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(1.0F));
  depth.at<float>(0, 0) = 9.0F;
  const cv::Mat kept = static_depth(depth, {}, DenseSettings{});
  EXPECT_EQ(kept.at<float>(0, 0), 0.0F);
  EXPECT_EQ(cv::countNonZero(kept), 99);
}

}  // namespace
}  // namespace stillslam
