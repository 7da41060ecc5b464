// The fusion mask a keyframe leaves beside the dense map (Dense.writeMasks): its tracking mask
// and which of its in-range readings the map did not take, read back as written.
#include <gtest/gtest.h>

#include "stillslam/dense/dense_frame.hpp"
#include "stillslam/dense/fusion_masks.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

TEST(FusionMask, MarksTheTrackingMaskAndTheReadingsLeftOut) {
  cv::Mat depth(40, 60, CV_32FC1, cv::Scalar(2.0F));
  depth.at<float>(0, 0) = 0.0F;  // no reading: never "left out"
  depth.at<float>(0, 1) = 9.0F;  // beyond the range: not the map's to take
  cv::Mat mask(40, 60, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(20, 10, 10, 10)).setTo(255);
  DenseSettings settings;
  settings.mask_dilation_px = 2;
  const cv::Mat fused = static_depth(depth, mask, settings);

  const cv::Mat bits = fusion_mask(mask, depth, fused, settings.max_depth);
  EXPECT_EQ(bits.at<std::uint8_t>(15, 25), kInTrackingMask | kLeftOut);
  EXPECT_EQ(bits.at<std::uint8_t>(15, 18), kLeftOut);  // the dilation's ring
  EXPECT_EQ(bits.at<std::uint8_t>(15, 17), 0);
  EXPECT_EQ(bits.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(bits.at<std::uint8_t>(0, 1), 0);
  EXPECT_EQ(cv::countNonZero(bits & kInTrackingMask), 100);
}

TEST(FusionMask, ReadsBackWhatWasWrittenAndNothingForAKeyframeWithout) {
  const test::TempDir run;
  cv::Mat bits(4, 5, CV_8UC1, cv::Scalar(kLeftOut));
  std::filesystem::create_directories(run / "dense_masks");
  write_png_atomically(fusion_mask_file(run.path(), 1.5), bits);
  EXPECT_EQ(fusion_mask_file(run.path(), 1.5).filename(), "1.500000.png");
  const cv::Mat read = read_fusion_mask(run.path(), 1.5);
  ASSERT_EQ(read.size(), bits.size());
  EXPECT_EQ(cv::countNonZero(read != bits), 0);
  EXPECT_TRUE(read_fusion_mask(run.path(), 2.0).empty());

  write_png_atomically(fusion_mask_file(run.path(), 3.0),
                       cv::Mat(4, 5, CV_8UC3, cv::Scalar::all(1)));
  EXPECT_THROW((void)read_fusion_mask(run.path(), 3.0), Error);
}

}  // namespace
}  // namespace stillslam
