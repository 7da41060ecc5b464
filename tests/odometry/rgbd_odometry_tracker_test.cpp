// The dense-odometry baseline registers depth from a separate depth camera (7-Scenes) before it
// uses it, as the SLAM system does, and leaves registered depth (TUM, Bonn) as it comes.
#include "stillslam/odometry/rgbd_odometry_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace stillslam {
namespace {

bool has_stage(const TrackingResult& result, const std::string& stage) {
  return std::any_of(result.stage_times.begin(), result.stage_times.end(),
                     [&stage](const StageTime& time) { return time.stage == stage; });
}

TEST(RgbdOdometryTracker, DepthFromASeparateDepthCameraIsRegisteredToColourFirst) {
  const PinholeCamera colour(525.0, 525.0, 320.0, 240.0, 640, 480);
  // The Kinect v1 of 7-Scenes: a longer focal length, so the depth camera sees less than the
  // colour camera and registered depth leaves the colour image's border without readings.
  const DepthCameraCalibration depth_camera{
      PinholeCamera(585.0, 585.0, 320.0, 240.0, 640, 480),
      SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.025, 0.0, 0.0))};
  RgbdFrame frame;
  frame.grey = cv::Mat(480, 640, CV_8UC1);
  cv::randu(frame.grey, 0, 255);
  frame.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0F));  // a wall 2 m away

  RgbdOdometryTracker registered(colour, RgbdOdometrySettings{}, depth_camera);
  RgbdOdometryTracker as_given(colour, RgbdOdometrySettings{});
  const TrackingResult with = registered.track(frame);
  const TrackingResult without = as_given.track(frame);
  EXPECT_TRUE(has_stage(with, "registration"));
  EXPECT_FALSE(has_stage(without, "registration"));

  const cv::Mat expected = DepthRegistration(depth_camera, colour).register_to_colour(frame.depth);
  EXPECT_EQ(with.features, cv::countNonZero(expected > 0.0F));
  EXPECT_EQ(without.features, 640 * 480);
  EXPECT_LT(with.features, without.features);
}

}  // namespace
}  // namespace stillslam
