#pragma once
// The stereo half of building a frame: the right image's ORB features, matched to the left
// keypoints along the rows (features/stereo_matcher), give each keypoint its depth and
// u_right — the measurements an RGB-D frame samples from its depth image.
#include <vector>

#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/features/stereo_matcher.hpp"
#include "stillslam/map/camera_rig.hpp"

namespace stillslam {

class StereoObservations {
 public:
  // `extractor` (the left image's, ORB-SLAM2 runs the same settings on both) must outlive this.
  StereoObservations(const CameraRig& rig, const OrbExtractor& extractor,
                     StereoMatcherSettings settings);

  // `left_grey`, `right_grey`: the rectified pair (CV_8UC1); `left` the features of left_grey
  // (after any filtering). Fills depth and u_right per left keypoint (0 and -1 where unmatched).
  void fill(const OrbFeatures& left, const cv::Mat& left_grey, const cv::Mat& right_grey,
            std::vector<float>& depth, std::vector<float>& u_right) const;

 private:
  const OrbExtractor& extractor_;
  StereoMatcher matcher_;
};

}  // namespace stillslam
