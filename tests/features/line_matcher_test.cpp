// Line matching: the geometric checks on hand-made segments, and matching a drawn image against
// a shifted copy, where every segment's true match is known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "feature_test_images.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_matcher.hpp"

namespace stillslam {
namespace {

Segment2d segment(double x1, double y1, double x2, double y2) {
  return {Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
}

TEST(LineGeometry, AngleDifferenceIsUndirected) {
  const Segment2d horizontal = segment(0, 0, 100, 0);
  EXPECT_NEAR(line_angle_difference(horizontal, segment(100, 5, 0, 5)), 0.0, 1e-12);
  EXPECT_NEAR(line_angle_difference(horizontal, segment(0, 0, 0, 50)), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(line_angle_difference(horizontal, segment(0, 0, 100, 100)), std::numbers::pi / 4,
              1e-12);
  EXPECT_NEAR(line_angle_difference(horizontal, segment(100, 100, 0, 0)), std::numbers::pi / 4,
              1e-12);
}

TEST(LineGeometry, OverlapAlongTheFirstSegment) {
  const Segment2d a = segment(0, 0, 100, 0);
  EXPECT_NEAR(line_overlap(a, segment(20, 3, 60, 3)), 1.0, 1e-12);    // contained
  EXPECT_NEAR(line_overlap(a, segment(150, 3, 50, 3)), 0.5, 1e-12);   // half of 100, reversed
  EXPECT_NEAR(line_overlap(a, segment(120, 0, 200, 0)), 0.0, 1e-12);  // beyond the end
  EXPECT_NEAR(line_overlap(a, segment(-50, 0, 200, 0)), 1.0, 1e-12);  // contains a
}

TEST(LineGeometry, ChecksOrientationDistanceAndOverlap) {
  const LineMatcherSettings settings;  // 10 deg, 40 px, 0.3 overlap
  const Segment2d a = segment(100, 100, 300, 100);
  EXPECT_TRUE(line_geometry_agrees(a, segment(110, 120, 310, 125), settings));
  EXPECT_FALSE(line_geometry_agrees(a, segment(100, 100, 300, 160), settings));  // 16.7 deg
  EXPECT_FALSE(line_geometry_agrees(a, segment(100, 150, 300, 150), settings));  // 50 px away
  EXPECT_FALSE(line_geometry_agrees(a, segment(290, 110, 500, 110), settings));  // 10 px overlap
}

TEST(LineMatcher, MatchesEverySideOfAShiftedImageToItsShiftedSelf) {
  const cv::Point shift(7, -4);
  const LineExtractor extractor;
  const LineFeatures before = extractor.extract(test::rectangles_image());
  const LineFeatures after = extractor.extract(test::rectangles_image(shift));
  const std::vector<cv::DMatch> matches = match_lines(before, after);
  const Eigen::Vector2d offset(shift.x, shift.y);
  int correct = 0;
  for (const cv::DMatch& match : matches) {
    const Segment2d& a = before.segments[static_cast<std::size_t>(match.queryIdx)];
    const Segment2d& b = after.segments[static_cast<std::size_t>(match.trainIdx)];
    // The shifted segment a + offset lies on b's line and overlaps it.
    const Segment2d moved{a.start + offset, a.end + offset};
    const double distance = std::max(std::abs(b.line().dot(moved.start.homogeneous())),
                                     std::abs(b.line().dot(moved.end.homogeneous())));
    if (distance < 1.5 && line_overlap(moved, b) > 0.5) {
      ++correct;
    }
  }
  // The 16 sides, found in both images (LSD's second octave adds twins of the long ones).
  EXPECT_GE(static_cast<int>(matches.size()), 14);
  EXPECT_EQ(correct, static_cast<int>(matches.size()));
  // One-to-one.
  std::vector<int> used(after.size(), 0);
  for (const cv::DMatch& match : matches) {
    EXPECT_EQ(++used[static_cast<std::size_t>(match.trainIdx)], 1);
  }
}

// Hand-made features: segments with given octaves and descriptors that differ from `base` in
// the first `flipped[i]` bits.
LineFeatures features_with(const std::vector<Segment2d>& segments, const std::vector<int>& octaves,
                           const cv::Mat& base, const std::vector<int>& flipped) {
  LineFeatures features;
  features.segments = segments;
  features.descriptors = cv::Mat(static_cast<int>(segments.size()), 32, CV_8UC1);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    cv::line_descriptor::KeyLine keyline;
    keyline.octave = octaves[i];
    keyline.class_id = static_cast<int>(i);
    features.keylines.push_back(keyline);
    cv::Mat row = features.descriptors.row(static_cast<int>(i));
    base.copyTo(row);
    for (int bit = 0; bit < flipped[i]; ++bit) {
      row.at<std::uint8_t>(0, bit / 8) ^= static_cast<std::uint8_t>(1U << (bit % 8));
    }
  }
  return features;
}

TEST(LineMatcher, RatioTestRefusesAmbiguityOnTheSameOctaveOnly) {
  cv::Mat base(1, 32, CV_8UC1);
  cv::RNG(9).fill(base, cv::RNG::UNIFORM, 0, 256);
  const Segment2d query_segment = segment(100, 100, 300, 100);
  const LineFeatures query = features_with({query_segment}, {0}, base, {0});
  const std::vector<Segment2d> two_candidates = {segment(105, 104, 305, 104),
                                                 segment(98, 110, 290, 111)};
  // 10 and 11 bits away: 10 >= 0.8 * 11, ambiguous.
  EXPECT_TRUE(match_lines(query, features_with(two_candidates, {0, 0}, base, {10, 11})).empty());
  // 10 and 40 bits away: the first is clearly the best.
  const auto clear = match_lines(query, features_with(two_candidates, {0, 0}, base, {10, 40}));
  ASSERT_EQ(clear.size(), 1U);
  EXPECT_EQ(clear[0].trainIdx, 0);
  EXPECT_FLOAT_EQ(clear[0].distance, 10.0F);
  // The runner-up on another octave is a twin of the same edge, not an ambiguity.
  const auto twins = match_lines(query, features_with(two_candidates, {0, 1}, base, {10, 11}));
  ASSERT_EQ(twins.size(), 1U);
  EXPECT_EQ(twins[0].trainIdx, 0);
  // Beyond max_distance nothing matches, however clear.
  EXPECT_TRUE(match_lines(query, features_with(two_candidates, {0, 0}, base, {90, 200})).empty());
}

TEST(LineMatcher, EachTrainSegmentGoesToTheClosestQuery) {
  cv::Mat base(1, 32, CV_8UC1);
  cv::RNG(10).fill(base, cv::RNG::UNIFORM, 0, 256);
  const LineFeatures train = features_with({segment(100, 100, 300, 100)}, {0}, base, {0});
  const LineFeatures query =
      features_with({segment(102, 103, 302, 103), segment(99, 96, 299, 97)}, {0, 0}, base, {20, 5});
  const auto matches = match_lines(query, train);
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_EQ(matches[0].queryIdx, 1);
}

}  // namespace
}  // namespace stillslam
