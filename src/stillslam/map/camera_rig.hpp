#pragma once
// The sensor a frame came from. RGB-D is treated as ORB-SLAM2 treats it: a pinhole colour
// camera plus a "virtual right image" u_right = u - bf / z, so RGB-D and rectified stereo share
// one observation model. Monocular rigs have no bf. Lines and fisheye models extend this later.
#include <optional>

#include "stillslam/camera/depth_registration.hpp"
#include "stillslam/camera/pinhole_camera.hpp"

namespace stillslam {

enum class SensorKind { monocular, stereo, rgbd };

struct CameraRig {
  SensorKind sensor = SensorKind::rgbd;
  PinholeCamera camera;
  double bf = 40.0;          // baseline (m) x fx; Camera.bf
  double close_depth = 3.0;  // metres: bf / fx * ThDepth; nearer points are "close"
  double depth_map_factor = 5000.0;
  // Set when depth arrives in the depth camera's own grid and must be registered to `camera`.
  std::optional<DepthCameraCalibration> depth_camera;

  [[nodiscard]] double baseline() const { return bf / camera.fx(); }
  [[nodiscard]] bool has_depth() const { return sensor != SensorKind::monocular; }
};

}  // namespace stillslam
