#include <gtest/gtest.h>

#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/nms.hpp"

namespace stillslam {
namespace {

Candidate candidate(int class_id, float score, cv::Rect2f box) {
  return {class_id, score, box, {}};
}

TEST(NonMaximumSuppression, DropsLowerScoredOverlapsOfTheSameClassOnly) {
  // b overlaps a with IoU 80/120 = 0.667 > 0.45; c overlaps a with IoU 20/180 = 0.11.
  const cv::Rect2f a(0, 0, 10, 10);
  const cv::Rect2f b(2, 0, 10, 10);
  const cv::Rect2f c(8, 0, 10, 10);
  ASSERT_NEAR(intersection_over_union(a, b), 80.0f / 120.0f, 1e-6f);
  const auto kept = suppress_non_maxima(
      {candidate(0, 0.6f, b), candidate(0, 0.9f, a), candidate(0, 0.5f, c), candidate(3, 0.7f, b)},
      0.45f, 0);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);  // a
  EXPECT_EQ(kept[1].class_id, 3);        // b of another class survives its overlap with a
  EXPECT_FLOAT_EQ(kept[2].score, 0.5f);  // c, little overlap
}

TEST(NonMaximumSuppression, IouThresholdDecidesAndMaxDetectionsCuts) {
  const cv::Rect2f a(0, 0, 10, 10);
  const cv::Rect2f b(2, 0, 10, 10);  // IoU 0.667
  EXPECT_EQ(suppress_non_maxima({candidate(0, 0.9f, a), candidate(0, 0.8f, b)}, 0.7f, 0).size(),
            2u);
  EXPECT_EQ(suppress_non_maxima({candidate(0, 0.9f, a), candidate(0, 0.8f, b)}, 0.6f, 0).size(),
            1u);
  const auto cut = suppress_non_maxima(
      {candidate(1, 0.3f, a), candidate(2, 0.9f, a), candidate(3, 0.5f, a)}, 0.45f, 2);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_EQ(cut[0].class_id, 2);
  EXPECT_EQ(cut[1].class_id, 3);
}

TEST(NonMaximumSuppression, KeepsMaskCoefficientsWithTheirBox) {
  const auto kept = suppress_non_maxima({{0, 0.9f, {0, 0, 4, 4}, {1.0f, 2.0f}}}, 0.45f, 0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].mask_coefficients, (std::vector<float>{1.0f, 2.0f}));
}

TEST(DetectionGeometry, PixelRectRoundsOutwardAndClips) {
  EXPECT_EQ(pixel_rect({10.2f, 5.7f, 20.0f, 10.0f}, {640, 480}), cv::Rect(10, 5, 21, 11));
  EXPECT_EQ(pixel_rect({-5.0f, 470.5f, 20.0f, 30.0f}, {640, 480}), cv::Rect(0, 470, 15, 10));
  EXPECT_TRUE(pixel_rect({700.0f, 0.0f, 5.0f, 5.0f}, {640, 480}).empty());
}

TEST(DetectionGeometry, MaskAreaIsTheBoxAreaWithoutAMask) {
  Detection detection;
  detection.box = {0.0f, 0.0f, 10.5f, 4.0f};
  EXPECT_EQ(mask_area(detection), 42);
  EXPECT_TRUE(covers(detection, {10.0f, 3.9f}));
  EXPECT_FALSE(covers(detection, {10.6f, 1.0f}));
}

}  // namespace
}  // namespace stillslam
