#pragma once
// Hand-placed keypoints for the dynamics tests: level 0, no pyramid, zero descriptors.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/orb_extractor.hpp"

namespace stillslam::test {

inline OrbFeatures features_at(const std::vector<cv::Point2f>& pixels) {
  OrbFeatures features;
  for (const cv::Point2f& p : pixels) {
    features.keypoints.emplace_back(p, 31.0F, 0.0F, 1.0F, 0);
    features.undistorted.push_back(p);
  }
  features.descriptors = cv::Mat::zeros(static_cast<int>(pixels.size()), 32, CV_8U);
  return features;
}

}  // namespace stillslam::test
