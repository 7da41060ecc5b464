#include "stillslam/odometry/rgbd_odometry_tracker.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/util/stopwatch.hpp"

namespace stillslam {
namespace {

cv::Mat to_cv(const SE3& transform) {
  cv::Mat out;
  const Eigen::Matrix4d m = transform.matrix();
  cv::eigen2cv(m, out);
  return out;
}

SE3 from_cv(const cv::Mat& rt) {
  Eigen::Matrix4d m;
  cv::cv2eigen(rt, m);
  return SE3::from_matrix(m);
}

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

}  // namespace

RgbdOdometryTracker::RgbdOdometryTracker(const PinholeCamera& camera,
                                         const RgbdOdometrySettings& settings,
                                         std::optional<DepthCameraCalibration> depth_camera,
                                         OdometryKeyframePolicy keyframe_policy)
    : undistorter_(camera), keyframe_policy_(keyframe_policy) {
  if (depth_camera) {
    registration_.emplace(*depth_camera, camera);
  }
  odometry_ = cv::rgbd::RgbdOdometry::create(
      camera.intrinsic_matrix(), static_cast<float>(settings.min_depth),
      static_cast<float>(settings.max_depth), static_cast<float>(settings.max_depth_diff),
      std::vector<int>(), std::vector<float>(),
      static_cast<float>(settings.max_points_part_percent) / 100.0f);
}

void RgbdOdometryTracker::make_keyframe(const cv::Ptr<cv::rgbd::OdometryFrame>& frame,
                                        const SE3& pose, double timestamp) {
  reference_ = Reference{frame, pose};
  keyframes_.push_back({timestamp, pose});
}

TrackingResult RgbdOdometryTracker::track(const RgbdFrame& frame) {
  TrackingResult result;
  Stopwatch stopwatch;
  cv::Mat depth = frame.depth;
  if (registration_) {
    depth = registration_->register_to_colour(depth);
    result.stage_times.push_back({"registration", stopwatch.elapsed_ms()});
    stopwatch.restart();
  }
  const cv::Mat grey = undistorter_.undistort_intensity(frame.grey);
  depth = undistorter_.undistort_depth(depth);
  auto current = cv::rgbd::OdometryFrame::create(grey, depth);
  odometry_->prepareFrameCache(current, cv::rgbd::OdometryFrame::CACHE_ALL);
  // The pixels the odometry can use: valid depth in range (OpenCV's level-0 mask; `mask` itself
  // stays empty unless the caller supplies one).
  result.features = current->pyramidMask.empty() ? 0 : cv::countNonZero(current->pyramidMask[0]);
  result.stage_times.push_back({"preprocess", stopwatch.elapsed_ms()});

  stopwatch.restart();
  if (!reference_) {
    make_keyframe(current, SE3(), frame.timestamp);
    last_pose_ = SE3();
    result.state = TrackingState::ok;
    result.pose = last_pose_;
    result.is_keyframe = true;
    result.stage_times.push_back({"odometry", stopwatch.elapsed_ms()});
    return result;
  }

  // Predict T_keyframe_current with constant velocity, then refine densely.
  const SE3 predicted_pose = last_pose_ * velocity_;
  const SE3 predicted_keyframe_current = reference_->pose.inverse() * predicted_pose;
  cv::Mat current_from_keyframe;
  const bool converged = odometry_->compute(reference_->frame, current, current_from_keyframe,
                                            to_cv(predicted_keyframe_current.inverse()));
  result.stage_times.push_back({"odometry", stopwatch.elapsed_ms()});

  stopwatch.restart();
  if (!converged) {
    // Carry the prediction through the gap and restart from this frame; the frame itself has
    // no measured pose, so it is reported lost and left out of the trajectory.
    last_pose_ = predicted_pose;
    reference_ = Reference{current, predicted_pose};
    result.state = TrackingState::lost;
    result.stage_times.push_back({"keyframe", stopwatch.elapsed_ms()});
    return result;
  }

  const SE3 keyframe_current = from_cv(current_from_keyframe).inverse();
  const SE3 pose = reference_->pose * keyframe_current;
  velocity_ = last_pose_.inverse() * pose;
  last_pose_ = pose;
  result.state = TrackingState::ok;
  result.pose = pose;
  if (keyframe_current.translation().norm() > keyframe_policy_.max_translation ||
      degrees(keyframe_current.rotation_angle()) > keyframe_policy_.max_rotation_degrees) {
    make_keyframe(current, pose, frame.timestamp);
    result.is_keyframe = true;
  }
  result.stage_times.push_back({"keyframe", stopwatch.elapsed_ms()});
  return result;
}

}  // namespace stillslam
