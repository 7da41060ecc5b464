#include "stillslam/features/orb_matcher.hpp"

#include <bitset>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "feature_test_images.hpp"

namespace stillslam {
namespace {

cv::Mat random_descriptors(int rows, unsigned seed) {
  cv::Mat descriptors(rows, 32, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(descriptors, cv::RNG::UNIFORM, 0, 256);
  return descriptors;
}

// Flips the first `bits` (distinct, <= 256) bits of row `row` in place.
void flip_bits(cv::Mat& descriptors, int row, int bits) {
  for (int bit = 0; bit < bits; ++bit) {
    descriptors.at<std::uint8_t>(row, bit / 8) ^= static_cast<std::uint8_t>(1U << (bit % 8));
  }
}

TEST(HammingDistance, AgreesWithOpenCvAndBitCounting) {
  const cv::Mat a = random_descriptors(50, 1);
  const cv::Mat b = random_descriptors(50, 2);
  for (int i = 0; i < a.rows; ++i) {
    int expected = 0;
    for (int byte = 0; byte < 32; ++byte) {
      expected += static_cast<int>(
          std::bitset<8>(a.at<std::uint8_t>(i, byte) ^ b.at<std::uint8_t>(i, byte)).count());
    }
    EXPECT_EQ(hamming_distance(a.row(i), b.row(i)), expected);
    EXPECT_EQ(hamming_distance(a.ptr<std::uint8_t>(i), b.ptr<std::uint8_t>(i)),
              static_cast<int>(cv::norm(a.row(i), b.row(i), cv::NORM_HAMMING)));
  }
  EXPECT_EQ(hamming_distance(a.row(3), a.row(3)), 0);
}

TEST(BruteForceMatching, FindsPerturbedCopiesAndAppliesThresholds) {
  const cv::Mat train = random_descriptors(300, 3);
  cv::Mat query = train.rowRange(0, 100).clone();
  for (int i = 0; i < 100; ++i) {
    flip_bits(query, i, i % 2 == 0 ? 10 : 60);  // even rows close, odd rows beyond TH_LOW
  }
  const std::vector<cv::DMatch> matches =
      match_descriptors(query, train, OrbMatcherSettings::kThLow, 0.75F);
  ASSERT_EQ(matches.size(), 50U);
  for (const cv::DMatch& match : matches) {
    EXPECT_EQ(match.queryIdx % 2, 0);
    EXPECT_EQ(match.trainIdx, match.queryIdx);
    EXPECT_EQ(match.distance, 10.0F);
  }
}

TEST(BruteForceMatching, RatioTestRejectsAmbiguousMatches) {
  cv::Mat train = random_descriptors(2, 4);
  train.row(0).copyTo(train.row(1));
  flip_bits(train, 1, 4);  // two near-identical candidates
  cv::Mat query = train.row(0).clone();
  flip_bits(query, 0, 2);
  EXPECT_TRUE(match_descriptors(query, train, 50, 0.75F).empty());
  EXPECT_EQ(match_descriptors(query, train, 50, 1.01F).size(), 1U);
}

TEST(BruteForceMatching, EachTrainFeatureIsUsedOnce) {
  const cv::Mat train = random_descriptors(20, 5);
  cv::Mat query;
  cv::vconcat(train.row(7), train.row(7), query);
  flip_bits(query, 1, 5);
  const std::vector<cv::DMatch> matches = match_descriptors(query, train, 50, 0.75F);
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_EQ(matches[0].queryIdx, 0);  // the exact copy wins
  EXPECT_EQ(matches[0].trainIdx, 7);
}

TEST(RotationHistogram, KeepsTheThreeDominantRotations) {
  RotationHistogram histogram(30);
  std::size_t index = 0;
  const auto add = [&](int count, float rotation) {
    for (int i = 0; i < count; ++i) {
      histogram.add(index++, 100.0F, 100.0F + rotation);
    }
  };
  add(50, 30.0F);  // dominant
  add(20, 60.0F);  // second
  add(8, -24.0F);  // third (336°), above 10 % of 50
  add(4, 180.0F);  // fourth: dropped
  add(3, 359.0F);  // rounds to 360° = bin 0, its own bin: dropped
  const std::vector<std::size_t> kept = histogram.consistent(3, 0.1F);
  EXPECT_EQ(kept.size(), 78U);
  EXPECT_EQ(kept.front(), 0U);
  EXPECT_EQ(kept.back(), 77U);
}

TEST(RotationHistogram, SecondaryBinsNeedTenPercentOfTheDominantOne) {
  RotationHistogram histogram(30);
  for (std::size_t i = 0; i < 100; ++i) {
    histogram.add(i, 0.0F, 0.0F);
  }
  for (std::size_t i = 100; i < 105; ++i) {
    histogram.add(i, 0.0F, 90.0F);  // 5 % of the dominant bin
  }
  EXPECT_EQ(histogram.consistent(3, 0.1F).size(), 100U);
}

TEST(ProjectionMatching, FindsFeaturesNearTheirPredictionOnly) {
  const OrbExtractor extractor;
  const OrbFeatures frame = extractor.extract(test::textured_image());
  ASSERT_GE(frame.size(), 500U);
  std::vector<ProjectionQuery> queries;
  for (std::size_t i = 0; i < 200; ++i) {
    cv::Mat descriptor = frame.descriptors.row(static_cast<int>(i)).clone();
    flip_bits(descriptor, 0, 20);
    const int octave = frame.keypoints[i].octave;
    queries.push_back({descriptor, frame.undistorted[i] + cv::Point2f(3.0F, -2.0F), 8.0F,
                       std::max(0, octave - 1), octave + 1});
  }
  const std::vector<int> found = match_by_projection(frame, queries);
  int correct = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    correct += found[q] == static_cast<int>(q) ? 1 : 0;
    EXPECT_TRUE(found[q] == -1 || found[q] == static_cast<int>(q)) << q << " -> " << found[q];
  }
  EXPECT_GE(correct, 190);

  // Predicted far away (outside the radius): nothing to match.
  std::vector<ProjectionQuery> far = {queries[0]};
  far[0].pixel = frame.undistorted[0] + cv::Point2f(40.0F, 0.0F);
  const std::vector<int> none = match_by_projection(frame, far);
  EXPECT_TRUE(none[0] == -1 || cv::norm(frame.undistorted[none[0]] - far[0].pixel) <= 8.0F);
  EXPECT_NE(none[0], 0);
  // Outside the allowed octaves: not matched either.
  std::vector<ProjectionQuery> wrong_level = {queries[0]};
  wrong_level[0].min_level = frame.keypoints[0].octave + 2;
  wrong_level[0].max_level = frame.keypoints[0].octave + 4;
  EXPECT_NE(match_by_projection(frame, wrong_level)[0], 0);
}

TEST(ProjectionMatching, RespectsThHigh) {
  const OrbExtractor extractor;
  const OrbFeatures frame = extractor.extract(test::textured_image());
  cv::Mat descriptor = frame.descriptors.row(0).clone();
  cv::bitwise_not(descriptor, descriptor);  // 256 bits away from itself
  const std::vector<ProjectionQuery> queries = {{descriptor, frame.undistorted[0], 4.0F, -1, -1}};
  OrbMatcherSettings settings;
  const std::vector<int> found = match_by_projection(frame, queries, settings);
  if (found[0] != -1) {
    EXPECT_LE(hamming_distance(descriptor.ptr<std::uint8_t>(), frame.descriptor(found[0])),
              settings.th_high);
  }
  EXPECT_NE(found[0], 0);
}

}  // namespace
}  // namespace stillslam
