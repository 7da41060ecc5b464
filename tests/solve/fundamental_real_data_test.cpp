// F from ORB matches between consecutive real frames of TUM fr3/walking_halfsphere (two people
// walking in front of a moving camera). The RANSAC consensus is the static background; its
// matches should sit well within a pixel of their epipolar lines, which is what makes eq. 11's
// distance usable to flag the moving points inside detected boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/solve/fundamental_ransac.hpp"
#include "support/shared_data.hpp"

namespace stillslam::solve {
namespace {

std::vector<std::filesystem::path> rgb_frames(const std::filesystem::path& sequence) {
  std::ifstream list(sequence / "rgb.txt");
  std::vector<std::filesystem::path> frames;
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line.front() == '#') {
      continue;
    }
    std::istringstream fields(line);
    std::string timestamp;
    std::string file;
    fields >> timestamp >> file;
    frames.push_back(sequence / file);
  }
  return frames;
}

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[index];
}

TEST(FundamentalRealData, StaticBackgroundMatchesLieWithinAPixelOfTheirEpipolarLines) {
  STILLSLAM_REQUIRE_SHARED(sequence,
                           "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only");
  const auto frames = rgb_frames(sequence);
  ASSERT_GE(frames.size(), 2U);

  const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  cv::BFMatcher matcher(cv::NORM_HAMMING, /*crossCheck=*/true);
  std::vector<double> inlier_distances;
  std::vector<double> outlier_distances;
  int total_matches = 0;

  std::vector<cv::KeyPoint> previous_keypoints;
  cv::Mat previous_descriptors;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const cv::Mat grey = cv::imread(frames[f].string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(grey.empty()) << frames[f];
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
    if (f > 0) {
      std::vector<cv::DMatch> matches;
      matcher.match(previous_descriptors, descriptors, matches);
      std::vector<Eigen::Vector2d> first;
      std::vector<Eigen::Vector2d> second;
      for (const auto& m : matches) {
        const cv::Point2f p1 = previous_keypoints[static_cast<std::size_t>(m.queryIdx)].pt;
        const cv::Point2f p2 = keypoints[static_cast<std::size_t>(m.trainIdx)].pt;
        first.emplace_back(p1.x, p1.y);
        second.emplace_back(p2.x, p2.y);
      }
      const FundamentalResult result = estimate_fundamental_ransac(first, second);
      ASSERT_TRUE(result.valid) << "frames " << f - 1 << "-" << f;
      std::vector<double> pair_inliers;
      for (std::size_t i = 0; i < first.size(); ++i) {
        const double d = epipolar_distance(result.F, first[i], second[i]);
        (result.inliers[i] ? pair_inliers : outlier_distances).push_back(d);
      }
      // Most matches between consecutive frames are background: the consensus must be most of
      // them, not a small coincidental set.
      EXPECT_GT(result.inlier_count, static_cast<int>(first.size() / 2)) << "frames " << f - 1;
      std::cout << "[ epipolar ] frames " << f - 1 << "-" << f << ": " << first.size()
                << " matches, " << result.inlier_count << " inliers, " << result.iterations
                << " iterations, inlier distance median " << quantile(pair_inliers, 0.5)
                << " px, p90 " << quantile(pair_inliers, 0.9) << " px\n";
      inlier_distances.insert(inlier_distances.end(), pair_inliers.begin(), pair_inliers.end());
      total_matches += static_cast<int>(first.size());
    }
    previous_keypoints = std::move(keypoints);
    previous_descriptors = descriptors;
  }

  ASSERT_FALSE(inlier_distances.empty());
  const auto below_one_px = std::count_if(inlier_distances.begin(), inlier_distances.end(),
                                          [](double d) { return d < 1.0; });
  const double fraction_below_one_px =
      static_cast<double>(below_one_px) / static_cast<double>(inlier_distances.size());
  std::cout << "[ epipolar ] all pairs: " << total_matches << " matches, "
            << inlier_distances.size() << " inliers; inlier distance p50 "
            << quantile(inlier_distances, 0.5) << " p90 " << quantile(inlier_distances, 0.9)
            << " p99 " << quantile(inlier_distances, 0.99) << " px; "
            << 100.0 * fraction_below_one_px << " % below 1 px";
  if (!outlier_distances.empty()) {
    std::cout << "; outlier distance p50 " << quantile(outlier_distances, 0.5) << " px";
  }
  std::cout << "\n";
  RecordProperty("inlier_fraction_below_1px", std::to_string(fraction_below_one_px));
  EXPECT_GT(fraction_below_one_px, 0.75);
}

}  // namespace
}  // namespace stillslam::solve
