#include "stillslam/features/orb_extractor.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_test_images.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

std::vector<int> count_per_level(const OrbFeatures& features, int levels) {
  std::vector<int> counts(levels, 0);
  for (const cv::KeyPoint& kp : features.keypoints) {
    ++counts.at(kp.octave);
  }
  return counts;
}

TEST(OrbExtractor, FillsEachLevelQuotaOnATexturedImage) {
  const OrbExtractor extractor;
  const OrbFeatures features = extractor.extract(test::textured_image());
  const std::vector<int>& quota = extractor.pyramid().feature_quota();
  const std::vector<int> counts = count_per_level(features, 8);
  for (int level = 0; level < 8; ++level) {
    EXPECT_EQ(counts[level], quota[level]) << "level " << level;
  }
  EXPECT_EQ(features.size(), 1000U);
  EXPECT_EQ(features.descriptors.rows, 1000);
  EXPECT_EQ(features.descriptors.cols, 32);
  EXPECT_EQ(features.descriptors.type(), CV_8UC1);
  EXPECT_EQ(features.undistorted.size(), features.size());
}

TEST(OrbExtractor, KeypointsAreInLevelZeroPixelsWithScaleAndOctave) {
  const OrbExtractor extractor;
  const cv::Mat image = test::textured_image();
  const OrbFeatures features = extractor.extract(image);
  for (const cv::KeyPoint& kp : features.keypoints) {
    const double scale = extractor.pyramid().scale(kp.octave);
    // Detected >= 19 px inside the level, i.e. >= 19 * scale inside level 0.
    EXPECT_GE(kp.pt.x, 19.0 * scale - 1e-3);
    EXPECT_GE(kp.pt.y, 19.0 * scale - 1e-3);
    EXPECT_LE(kp.pt.x, image.cols - 19.0 * scale + 1.0);
    EXPECT_LE(kp.pt.y, image.rows - 19.0 * scale + 1.0);
    EXPECT_NEAR(kp.size, 31.0 * scale, 1e-3);
    EXPECT_GE(kp.angle, 0.0F);
    EXPECT_LT(kp.angle, 360.0F);
  }
}

TEST(OrbExtractor, QuadtreeSpreadsKeypointsOverTheImage) {
  const OrbExtractor extractor;
  const cv::Mat image = test::textured_image();
  const OrbFeatures features = extractor.extract(image);
  // 16 x 12 cells over the detectable area (19 px from the border): the quadtree should leave
  // hardly any of them empty.
  constexpr int kCols = 16;
  constexpr int kRows = 12;
  const cv::Rect2f area(19.0F, 19.0F, image.cols - 38.0F, image.rows - 38.0F);
  std::vector<int> occupied(kCols * kRows, 0);
  for (const cv::KeyPoint& kp : features.keypoints) {
    const int col =
        std::clamp(static_cast<int>((kp.pt.x - area.x) * kCols / area.width), 0, kCols - 1);
    const int row =
        std::clamp(static_cast<int>((kp.pt.y - area.y) * kRows / area.height), 0, kRows - 1);
    occupied[row * kCols + col] = 1;
  }
  const int filled = std::count(occupied.begin(), occupied.end(), 1);
  EXPECT_GE(filled, static_cast<int>(std::ceil(0.9 * kCols * kRows)));
}

TEST(OrbExtractor, MaskExcludesRegionsAndQuotaMovesElsewhere) {
  const OrbExtractor extractor;
  const cv::Mat image = test::textured_image();
  cv::Mat mask(image.size(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(200, 100, 250, 250)).setTo(0);
  const OrbFeatures features = extractor.extract(image, mask);
  for (const cv::KeyPoint& kp : features.keypoints) {
    EXPECT_NE(mask.at<std::uint8_t>(cvRound(kp.pt.y), cvRound(kp.pt.x)), 0) << kp.pt;
  }
  EXPECT_EQ(features.size(), 1000U);
}

TEST(OrbExtractor, IsDeterministic) {
  OrbExtractorSettings settings;
  settings.threshold_mode = FastThresholdMode::adaptive;
  const OrbExtractor extractor(settings);
  const cv::Mat image = test::textured_image();
  const OrbFeatures a = extractor.extract(image);
  const OrbFeatures b = extractor.extract(image);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt);
    EXPECT_EQ(a.keypoints[i].octave, b.keypoints[i].octave);
    EXPECT_EQ(a.keypoints[i].angle, b.keypoints[i].angle);
  }
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0.0);
}

// A second extraction of the same image with a mask, on the first one's cached pyramid and
// FAST corners, gives exactly what a fresh extraction with that mask gives (fixed thresholds,
// and adaptive ones, whose threshold the mask changes).
TEST(OrbExtractor, ASecondExtractionOnTheCacheEqualsAFreshOne) {
  const cv::Mat image = test::textured_image();
  cv::Mat mask(image.size(), CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(200, 100, 250, 250)).setTo(0);
  for (const FastThresholdMode mode : {FastThresholdMode::fixed, FastThresholdMode::adaptive}) {
    OrbExtractorSettings settings;
    settings.threshold_mode = mode;
    const OrbExtractor extractor(settings);
    OrbImageCache cache;
    (void)extractor.extract(image, {}, &cache);
    const OrbFeatures reused = extractor.extract(image, mask, &cache);
    const OrbFeatures fresh = extractor.extract(image, mask);
    ASSERT_EQ(reused.size(), fresh.size()) << to_string(mode);
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      EXPECT_EQ(reused.keypoints[i].pt, fresh.keypoints[i].pt);
      EXPECT_EQ(reused.keypoints[i].octave, fresh.keypoints[i].octave);
      EXPECT_EQ(reused.keypoints[i].angle, fresh.keypoints[i].angle);
      EXPECT_EQ(reused.keypoints[i].response, fresh.keypoints[i].response);
    }
    EXPECT_EQ(cv::norm(reused.descriptors, fresh.descriptors, cv::NORM_HAMMING), 0.0);
    // Another image replaces the cache's contents instead of reading them.
    const cv::Mat other = image.t();
    const OrbFeatures other_fresh = extractor.extract(other);
    const OrbFeatures other_cached = extractor.extract(other, {}, &cache);
    EXPECT_EQ(cv::norm(other_cached.descriptors, other_fresh.descriptors, cv::NORM_HAMMING), 0.0);
  }
}

TEST(OrbExtractor, DescriptorsAreRotationInvariantOnARealFrame) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kKitchenFrame0);
  const cv::Mat image = test::read_grey(frame);
  const cv::Point2f centre(image.cols / 2.0F, image.rows / 2.0F);
  const cv::Mat rotation = cv::getRotationMatrix2D(centre, 30.0, 1.0);
  cv::Mat rotated;
  cv::warpAffine(image, rotated, rotation, image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);

  const OrbExtractor extractor;
  const OrbFeatures original = extractor.extract(image);
  const OrbFeatures turned = extractor.extract(rotated);
  // Pure descriptor matching, no orientation check: the descriptors alone must carry the match.
  const std::vector<cv::DMatch> matches =
      match_descriptors(original.descriptors, turned.descriptors, OrbMatcherSettings::kThLow, 0.8F);
  ASSERT_GE(matches.size(), 200U);

  // The keypoint angle turns by the image rotation: direction (1, 0) maps to (r00, r10).
  const double expected_turn =
      std::atan2(rotation.at<double>(1, 0), rotation.at<double>(0, 0)) * 180.0 / CV_PI;
  int correct = 0;
  int angle_consistent = 0;
  for (const cv::DMatch& match : matches) {
    const cv::KeyPoint& a = original.keypoints[match.queryIdx];
    const cv::KeyPoint& b = turned.keypoints[match.trainIdx];
    const cv::Point2f predicted(
        static_cast<float>(rotation.at<double>(0, 0) * a.pt.x + rotation.at<double>(0, 1) * a.pt.y +
                           rotation.at<double>(0, 2)),
        static_cast<float>(rotation.at<double>(1, 0) * a.pt.x + rotation.at<double>(1, 1) * a.pt.y +
                           rotation.at<double>(1, 2)));
    const double tolerance = 3.0 * extractor.pyramid().scale(std::max(a.octave, b.octave));
    if (cv::norm(predicted - b.pt) <= tolerance) {
      ++correct;
      const double turn = std::remainder(b.angle - a.angle - expected_turn, 360.0);
      angle_consistent += std::abs(turn) < 15.0 ? 1 : 0;
    }
  }
  const double correct_fraction = static_cast<double>(correct) / matches.size();
  RecordProperty("matches", static_cast<int>(matches.size()));
  RecordProperty("correct", correct);
  EXPECT_GE(correct_fraction, 0.85) << correct << " of " << matches.size();
  EXPECT_GE(angle_consistent, static_cast<int>(0.9 * correct));
}

TEST(OrbExtractor, UndistortsKeypointsWithTheCamera) {
  const RadialTangentialDistortion distortion{0.04, -0.1, -0.0007, -0.00014, 0.0};
  const PinholeCamera camera(542.8, 542.6, 315.6, 237.8, 640, 480, distortion);
  const OrbExtractor extractor({}, camera);
  const OrbFeatures features = extractor.extract(test::textured_image());
  ASSERT_FALSE(features.empty());
  std::vector<cv::Point2f> distorted;
  for (const cv::KeyPoint& kp : features.keypoints) {
    distorted.push_back(kp.pt);
  }
  std::vector<cv::Point2f> expected;
  cv::undistortPoints(distorted, expected, camera.intrinsic_matrix(), distortion.as_cv(),
                      cv::noArray(), camera.intrinsic_matrix());
  double largest_shift = 0.0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    EXPECT_NEAR(features.undistorted[i].x, expected[i].x, 1e-3);
    EXPECT_NEAR(features.undistorted[i].y, expected[i].y, 1e-3);
    largest_shift = std::max(largest_shift, cv::norm(features.undistorted[i] - distorted[i]));
  }
  EXPECT_GT(largest_shift, 1.0);  // the distortion is real, so corners move
  // Without distortion the undistorted points are the keypoints.
  const OrbFeatures plain =
      OrbExtractor({}, PinholeCamera(500, 500, 320, 240, 640, 480)).extract(test::textured_image());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain.undistorted[i], plain.keypoints[i].pt);
  }
}

TEST(OrbExtractor, GridRadiusSearchAgreesWithALinearScan) {
  const OrbExtractor extractor;
  const OrbFeatures features = extractor.extract(test::textured_image());
  const std::vector<cv::Point2f> centres = {{320, 240}, {25, 30}, {630, 470}, {100, 400}};
  for (const cv::Point2f& c : centres) {
    for (const auto& [min_level, max_level] : {std::pair{-1, -1}, std::pair{1, 3}}) {
      std::vector<std::size_t> expected;
      for (std::size_t i = 0; i < features.size(); ++i) {
        const int octave = features.keypoints[i].octave;
        const bool in_levels = min_level < 0 || (octave >= min_level && octave <= max_level);
        if (in_levels && cv::norm(features.undistorted[i] - c) <= 25.0) {
          expected.push_back(i);
        }
      }
      EXPECT_EQ(features.grid.features_in_area(c.x, c.y, 25.0F, min_level, max_level), expected)
          << c;
    }
  }
}

// The extractor runs FAST once per level at the lowest threshold and filters each cell by score;
// that is only the same as running FAST at each cell's threshold if OpenCV's non-maximum
// suppression keeps exactly the higher-threshold corners among the lower-threshold ones.
TEST(OrbExtractor, FastScoreFilterEqualsAHigherThreshold) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kKitchenFrame0);
  const cv::Mat image = test::read_grey(frame);
  for (const auto& [low, high] : {std::pair{4, 7}, std::pair{7, 20}, std::pair{5, 33}}) {
    std::vector<cv::KeyPoint> direct;
    std::vector<cv::KeyPoint> filtered;
    cv::FAST(image, direct, high, true);
    cv::FAST(image, filtered, low, true);
    std::erase_if(filtered, [&](const cv::KeyPoint& kp) { return kp.response < high; });
    ASSERT_EQ(direct.size(), filtered.size()) << low << " -> " << high;
    for (std::size_t i = 0; i < direct.size(); ++i) {
      EXPECT_EQ(direct[i].pt, filtered[i].pt);
    }
  }
}

TEST(OrbExtractor, RejectsBadInput) {
  const OrbExtractor extractor;
  EXPECT_THROW((void)extractor.extract(cv::Mat()), Error);
  EXPECT_THROW((void)extractor.extract(cv::Mat(48, 64, CV_8UC3)), Error);
  EXPECT_THROW((void)extractor.extract(cv::Mat(48, 64, CV_8UC1), cv::Mat(10, 10, CV_8UC1)), Error);
  OrbExtractorSettings bad;
  bad.ini_th_fast = 0;
  EXPECT_THROW(OrbExtractor{bad}, Error);
  // A tiny image yields no features, not a crash.
  EXPECT_TRUE(extractor.extract(cv::Mat(30, 30, CV_8UC1, cv::Scalar(9))).empty());
}

}  // namespace
}  // namespace stillslam
