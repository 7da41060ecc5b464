// Stereo matching on synthetic rectified pairs: the right image is the left one shifted along
// the rows by a known (sub-pixel) disparity, so every match's depth is known exactly.
#include "stillslam/features/stereo_matcher.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "feature_test_images.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr double kFx = 400.0;
constexpr double kBaseline = 0.1;
constexpr double kBf = kFx * kBaseline;

// right(x, y) = left(x + disparity, y + rows): a fronto-parallel plane at depth bf / disparity,
// optionally with the right camera `rows` lower (an unrectified pair).
cv::Mat shifted(const cv::Mat& left, double disparity, double rows = 0.0) {
  const cv::Mat transform = (cv::Mat_<double>(2, 3) << 1, 0, disparity, 0, 1, rows);
  cv::Mat right;
  cv::warpAffine(left, right, transform, left.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REFLECT);
  return right;
}

struct Pair {
  OrbFeatures left, right;
  std::vector<cv::Mat> left_levels, right_levels;
};

Pair extract_pair(const cv::Mat& left, const cv::Mat& right) {
  const OrbExtractor extractor;
  Pair pair;
  pair.left = extractor.extract(left);
  pair.right = extractor.extract(right);
  pair.left_levels = extractor.pyramid().build(left);
  pair.right_levels = extractor.pyramid().build(right);
  return pair;
}

TEST(StereoMatcher, RecoversSubPixelDisparityOfAShiftedImage) {
  const cv::Mat left = test::textured_image({640, 480});
  const double disparity = 12.3;
  const Pair pair = extract_pair(left, shifted(left, disparity));
  const StereoMatcher matcher({}, kBf, kFx);
  const StereoMatches matches =
      matcher.match(pair.left, pair.left_levels, pair.right, pair.right_levels);

  ASSERT_EQ(matches.depth.size(), pair.left.size());
  // Most keypoints find their partner (FAST does not fire at exactly the same corners in the
  // shifted image, and the partner must be on a neighbouring octave).
  EXPECT_GT(matches.matched, static_cast<int>(pair.left.size() / 2));
  int level0 = 0;
  double level0_error = 0.0;
  for (std::size_t i = 0; i < matches.depth.size(); ++i) {
    if (matches.depth[i] <= 0.0F) {
      EXPECT_EQ(matches.u_right[i], -1.0F);
      continue;
    }
    const double found = pair.left.keypoints[i].pt.x - matches.u_right[i];
    EXPECT_NEAR(matches.depth[i], kBf / found, 1e-3 * kBf / found);
    // A keypoint of level l is refined in pixels of that level: scale(l) level-0 pixels each.
    EXPECT_NEAR(found, disparity, 0.5 * pair.left.pyramid.scale(pair.left.keypoints[i].octave));
    if (pair.left.keypoints[i].octave == 0) {
      ++level0;
      level0_error += std::abs(found - disparity);
    }
  }
  ASSERT_GT(level0, 50);
  // The parabola fit makes level-0 matches sub-pixel: mean error well under half a pixel.
  EXPECT_LT(level0_error / level0, 0.2);
}

// Disparities of the accepted matches (level-0 pixels).
std::vector<double> disparities(const Pair& pair, const StereoMatches& matches) {
  std::vector<double> found;
  for (std::size_t i = 0; i < matches.depth.size(); ++i) {
    if (matches.depth[i] > 0.0F) {
      found.push_back(pair.left.keypoints[i].pt.x - matches.u_right[i]);
    }
  }
  return found;
}

TEST(StereoMatcher, DepthLimitsBoundTheDisparity) {
  const cv::Mat left = test::textured_image({640, 480});
  const double disparity = 10.0;  // depth 4 m
  const Pair pair = extract_pair(left, shifted(left, disparity));
  const int unlimited = StereoMatcher({}, kBf, kFx)
                            .match(pair.left, pair.left_levels, pair.right, pair.right_levels)
                            .matched;
  // Limits that exclude the true disparity leave only the few look-alike matches of the
  // blob texture, each inside the limits.
  StereoMatcherSettings far_only;
  far_only.max_depth = 3.0;  // disparity must exceed 13.3 px
  const StereoMatches far = StereoMatcher(far_only, kBf, kFx)
                                .match(pair.left, pair.left_levels, pair.right, pair.right_levels);
  for (const double d : disparities(pair, far)) {
    EXPECT_GT(d, kBf / 3.0 - 1e-3);
  }
  StereoMatcherSettings near_only;
  near_only.min_depth = 5.0;  // disparity must stay below 8 px
  const StereoMatches near = StereoMatcher(near_only, kBf, kFx)
                                 .match(pair.left, pair.left_levels, pair.right, pair.right_levels);
  for (const double d : disparities(pair, near)) {
    EXPECT_LT(d, kBf / 5.0 + 1e-3);
  }
  EXPECT_LT(far.matched * 5, unlimited);
  EXPECT_LT(near.matched * 5, unlimited);
  StereoMatcherSettings around;
  around.min_depth = 3.0;
  around.max_depth = 5.0;
  const StereoMatches some = StereoMatcher(around, kBf, kFx)
                                 .match(pair.left, pair.left_levels, pair.right, pair.right_levels);
  EXPECT_GT(some.matched * 10, unlimited * 9);  // the limits keep the true matches
}

TEST(StereoMatcher, SearchesOnlyAlongTheRow) {
  // A right camera 8 rows lower: a level-0 keypoint's partner is outside its band of +-2 rows,
  // so the true disparity is never found there.
  const cv::Mat left = test::textured_image({640, 480});
  const Pair aligned = extract_pair(left, shifted(left, 9.0));
  const Pair offset = extract_pair(left, shifted(left, 9.0, 8.0));
  const StereoMatcher matcher({}, kBf, kFx);
  const StereoMatches good =
      matcher.match(aligned.left, aligned.left_levels, aligned.right, aligned.right_levels);
  const StereoMatches bad =
      matcher.match(offset.left, offset.left_levels, offset.right, offset.right_levels);
  for (std::size_t i = 0; i < bad.depth.size(); ++i) {
    if (bad.depth[i] > 0.0F && offset.left.keypoints[i].octave == 0) {
      EXPECT_GT(std::abs(offset.left.keypoints[i].pt.x - bad.u_right[i] - 9.0), 0.5);
    }
  }
  EXPECT_GT(good.matched, 4 * bad.matched);
}

TEST(StereoMatcher, MedianSadRemovesMatchesOnAnOccludingPatch) {
  // A patch pasted into the right image only: keypoints there match nothing that fits, and the
  // ones that find a descriptor partner have a SAD far above the median.
  const cv::Mat left = test::textured_image({640, 480});
  cv::Mat right = shifted(left, 11.0);
  const cv::Mat other = test::textured_image({640, 480}, 99);
  other(cv::Rect(200, 150, 160, 160)).copyTo(right(cv::Rect(200, 150, 160, 160)));
  const Pair pair = extract_pair(left, right);
  const StereoMatches matches =
      StereoMatcher({}, kBf, kFx).match(pair.left, pair.left_levels, pair.right, pair.right_levels);
  for (std::size_t i = 0; i < matches.depth.size(); ++i) {
    if (matches.depth[i] > 0.0F) {
      const double found = pair.left.keypoints[i].pt.x - matches.u_right[i];
      EXPECT_NEAR(found, 11.0, 0.5 * pair.left.pyramid.scale(pair.left.keypoints[i].octave))
          << "keypoint " << i << " at " << pair.left.keypoints[i].pt;
    }
  }
  EXPECT_GT(matches.matched, 200);
}

TEST(StereoMatcher, RefusesNonPositiveBaseline) {
  EXPECT_THROW(StereoMatcher({}, 0.0, kFx), Error);
  EXPECT_THROW(StereoMatcher({}, kBf, -1.0), Error);
}

}  // namespace
}  // namespace stillslam
