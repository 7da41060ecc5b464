#pragma once
// Frames for the map tests: keypoints with depth and line segments at known places, at the
// identity pose.
#include <memory>

#include "stillslam/map/frame.hpp"

namespace stillslam::test {

// A frame with `points` keypoints (with depth) and `segments` line segments, at the identity.
inline Frame make_frame(std::uint64_t id, std::size_t points, std::size_t segments = 0) {
  auto rig = std::make_shared<CameraRig>();
  rig->camera = PinholeCamera(500, 500, 320, 240, 640, 480);
  FeatureObservations observations;
  for (std::size_t i = 0; i < points; ++i) {
    cv::KeyPoint keypoint(static_cast<float>(10 + i), 20.0F, 31.0F, 0.0F, 0.0F, 0);
    observations.features.keypoints.push_back(keypoint);
    observations.features.undistorted.push_back(keypoint.pt);
  }
  observations.features.descriptors = cv::Mat::zeros(static_cast<int>(points), 32, CV_8U);
  observations.depth.assign(points, 2.0F);
  observations.u_right.assign(points, 300.0F);
  LineFeatures& lines = observations.lines.features;
  lines.keylines.resize(segments);
  for (auto& keyline : lines.keylines) {
    keyline.octave = 0;  // KeyLine's constructor leaves it unset
  }
  for (std::size_t i = 0; i < segments; ++i) {
    const double v = 10.0 + 5.0 * static_cast<double>(i);
    lines.segments.push_back({{10.0, v}, {200.0, v}});
  }
  // Segment i's descriptor: i in its first byte.
  lines.descriptors = cv::Mat::zeros(static_cast<int>(segments), 32, CV_8U);
  for (std::size_t i = 0; i < segments; ++i) {
    lines.descriptors.at<std::uint8_t>(static_cast<int>(i), 0) = static_cast<std::uint8_t>(i);
  }
  observations.lines.from_depth.resize(segments);
  Frame frame(id, static_cast<double>(id), rig, std::move(observations));
  frame.set_pose(SE3());
  return frame;
}

}  // namespace stillslam::test
