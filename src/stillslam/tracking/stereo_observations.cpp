#include "stillslam/tracking/stereo_observations.hpp"

#include <utility>

namespace stillslam {

StereoObservations::StereoObservations(const CameraRig& rig, const OrbExtractor& extractor,
                                       StereoMatcherSettings settings)
    : extractor_(extractor), matcher_(settings, rig.bf, rig.camera.fx()) {}

void StereoObservations::fill(const OrbFeatures& left, const cv::Mat& left_grey,
                              const cv::Mat& right_grey, std::vector<float>& depth,
                              std::vector<float>& u_right) const {
  // The right image keeps all its features: a left keypoint may match anywhere on its row.
  OrbImageCache right_cache;
  const OrbFeatures right = extractor_.extract(right_grey, {}, &right_cache);
  StereoMatches matches =
      matcher_.match(left, extractor_.pyramid().build(left_grey), right, right_cache.levels);
  depth = std::move(matches.depth);
  u_right = std::move(matches.u_right);
}

}  // namespace stillslam
