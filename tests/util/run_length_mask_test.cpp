// Run-length coded masks decode to the image they were made of, and cost far less than it.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stillslam/util/run_length_mask.hpp"

namespace stillslam {
namespace {

TEST(RunLengthMask, DecodesToTheMaskItWasMadeOf) {
  cv::Mat mask(48, 64, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {20, 20}, 9, cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, {50, 0, 14, 48}, cv::Scalar(7), cv::FILLED);  // touches the row ends
  mask.at<std::uint8_t>(0, 0) = 1;                                  // set first pixel
  const RunLengthMask encoded = RunLengthMask::encode(mask);
  EXPECT_TRUE(encoded.any_set());
  EXPECT_EQ(encoded.size(), mask.size());
  const cv::Mat decoded = encoded.decode(mask.size());
  ASSERT_EQ(decoded.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(decoded != (mask != 0)), 0);
  EXPECT_LT(encoded.bytes(), mask.total() / 4);
}

TEST(RunLengthMask, AnEmptyOrClearMaskDecodesToZerosAtAnySize) {
  EXPECT_FALSE(RunLengthMask().any_set());
  EXPECT_EQ(cv::countNonZero(RunLengthMask().decode({32, 24})), 0);
  const RunLengthMask clear = RunLengthMask::encode(cv::Mat(24, 32, CV_8UC1, cv::Scalar(0)));
  EXPECT_FALSE(clear.any_set());
  EXPECT_EQ(cv::countNonZero(clear.decode({64, 48})), 0);
}

TEST(RunLengthMask, RefusesOtherTypesAndSizes) {
  EXPECT_THROW((void)RunLengthMask::encode(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1))),
               std::invalid_argument);
  const RunLengthMask set = RunLengthMask::encode(cv::Mat(4, 4, CV_8UC1, cv::Scalar(255)));
  EXPECT_THROW((void)set.decode({8, 8}), std::invalid_argument);
}

}  // namespace
}  // namespace stillslam
