#pragma once
// The baseline tracker: OpenCV contrib's dense photometric RGB-D odometry (Steinbruecker et al.)
// against the last keyframe, with a constant-velocity prediction. No map, no loop closing:
// it is the yardstick the SLAM system is compared against (`--tracker rgbd-odometry`).
#include <optional>

#include <opencv2/rgbd.hpp>

#include "stillslam/camera/depth_registration.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/odometry/image_undistorter.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam {

// When the baseline starts a new reference frame: tracking against a keyframe instead of the
// previous frame stops the per-frame error from integrating while the camera is slow.
struct OdometryKeyframePolicy {
  double max_translation = 0.10;      // metres from the keyframe
  double max_rotation_degrees = 8.0;  // degrees from the keyframe
};

class RgbdOdometryTracker final : public RgbdTracker {
 public:
  // `depth_camera`: set when depth arrives in the depth camera's own grid (7-Scenes); each
  // depth image is then registered to the colour camera first, as the SLAM system does.
  RgbdOdometryTracker(const PinholeCamera& camera, const RgbdOdometrySettings& settings,
                      std::optional<DepthCameraCalibration> depth_camera = std::nullopt,
                      OdometryKeyframePolicy keyframe_policy = {});

  [[nodiscard]] std::string name() const override { return "rgbd-odometry"; }
  TrackingResult track(const RgbdFrame& frame) override;
  [[nodiscard]] Trajectory keyframe_trajectory() const override { return keyframes_; }

 private:
  struct Reference {
    cv::Ptr<cv::rgbd::OdometryFrame> frame;
    SE3 pose;  // T_world_keyframe
  };

  void make_keyframe(const cv::Ptr<cv::rgbd::OdometryFrame>& frame, const SE3& pose,
                     double timestamp);

  std::optional<DepthRegistration> registration_;
  ImageUndistorter undistorter_;
  OdometryKeyframePolicy keyframe_policy_;
  cv::Ptr<cv::rgbd::RgbdOdometry> odometry_;
  std::optional<Reference> reference_;
  SE3 last_pose_;  // T_world_camera of the previous frame
  SE3 velocity_;   // T_previous_current of the last step, for the prediction
  Trajectory keyframes_;
};

}  // namespace stillslam
