#pragma once
// Registration of a depth image to the colour camera, for RGB-D sensors whose depth is delivered
// in the depth camera's own pixel grid (Microsoft 7-Scenes, a raw Kinect v1 stream). Tracking
// samples depth at colour keypoints, so every depth reading must first be moved to the colour
// pixel that sees the same surface: back-project with the depth intrinsics, transform by the
// depth-to-colour extrinsics, project with the colour intrinsics (and its distortion, since
// keypoints sample depth at their distorted position), keep the nearest surface per pixel.
#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct DepthCameraCalibration {
  PinholeCamera camera;   // intrinsics of the depth image (its distortion is not modelled)
  SE3 colour_from_depth;  // p_colour = colour_from_depth * p_depth
};

class DepthRegistration {
 public:
  DepthRegistration(DepthCameraCalibration depth, PinholeCamera colour);

  // `depth`: CV_32FC1 metres in the depth camera's grid (its size), 0 = no reading.
  // Returns CV_32FC1 metres in the colour camera's grid; 0 where no depth reading lands
  // (outside the depth camera's view, or occluded from it). Throws Error on a wrong size/type.
  [[nodiscard]] cv::Mat register_to_colour(const cv::Mat& depth) const;

 private:
  DepthCameraCalibration depth_;
  PinholeCamera colour_;
};

}  // namespace stillslam
