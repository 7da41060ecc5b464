#pragma once
// The epipolar test between consecutive frames (enhanced-YOLOv7 paper eq. 11; YPL-SLAM eqs 1-3):
// each current keypoint is followed back into the previous image by pyramidal Lucas-Kanade,
// F is estimated by RANSAC from the correspondences of points outside movable objects, and the
// points to be judged get their distance to the epipolar line F p_previous.
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dynamics/dynamics_settings.hpp"
#include "stillslam/features/orb_extractor.hpp"

namespace stillslam {

struct EpipolarEvidence {
  std::optional<Eigen::Matrix3d> fundamental;  // p_current^T F p_previous = 0 (undistorted px)
  // Per keypoint, pixels; NaN where it was not asked for, has no reliable correspondence, or
  // no F could be estimated.
  std::vector<double> distance;
  int reference_pairs = 0;  // correspondences F was estimated from
  int fundamental_inliers = 0;

  [[nodiscard]] bool measured(std::size_t i) const { return distance[i] == distance[i]; }
};

class EpipolarCheck {
 public:
  EpipolarCheck(EpipolarCheckSettings settings, PinholeCamera camera);

  // `reference[i]`: keypoint i lies outside every movable object and may support F;
  // `judged[i]`: keypoint i needs its distance. The keypoints are followed back into the image
  // settings.frame_gap calls earlier (the oldest kept one at the start); without an earlier
  // image nothing is measured. Either way `grey` is kept for the calls to come.
  EpipolarEvidence measure(const cv::Mat& grey, const OrbFeatures& features,
                           const std::vector<bool>& reference, const std::vector<bool>& judged);

  [[nodiscard]] const EpipolarCheckSettings& settings() const { return settings_; }

 private:
  // An image the test may follow points into or out of. Its Lucas-Kanade pyramid (levels and
  // their Scharr derivatives, ~5 ms at 640x480) is built the first time a test needs it: a
  // frame whose test is skipped (no judged points) and whose successor frame_gap later skips
  // too never pays for one.
  struct FlowImage {
    cv::Mat grey;
    std::vector<cv::Mat> pyramid;  // empty until built
  };
  const std::vector<cv::Mat>& pyramid_of(FlowImage& image) const;

  // Follows `pixels` of `current` back into `previous` and returns, per pixel, where it was,
  // or nullopt where the forward-backward round trip says the correspondence is unreliable.
  // Each point is followed independently, so the answer for one does not depend on the others
  // asked with it.
  [[nodiscard]] std::vector<std::optional<cv::Point2f>> follow_back(
      const std::vector<cv::Mat>& current, const std::vector<cv::Mat>& previous,
      const std::vector<cv::Point2f>& pixels) const;

  // The test proper between two images (measure() keeps the images).
  EpipolarEvidence compare(FlowImage& current, FlowImage& previous, const OrbFeatures& features,
                           const std::vector<bool>& reference,
                           const std::vector<bool>& judged) const;

  [[nodiscard]] std::vector<cv::Point2f> undistort(const std::vector<cv::Point2f>& pixels) const;
  // follow_back()'s answers undistorted; NaN where a point has none.
  [[nodiscard]] std::vector<cv::Point2f> undistort_found(
      const std::vector<std::optional<cv::Point2f>>& earlier) const;

  EpipolarCheckSettings settings_;
  PinholeCamera camera_;
  std::deque<FlowImage> earlier_;  // oldest first, at most frame_gap
};

}  // namespace stillslam
