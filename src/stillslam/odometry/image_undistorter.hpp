#pragma once
// Undistorts colour and depth images once per frame for trackers that assume an ideal pinhole
// (the dense odometry baseline). Depth is remapped with nearest-neighbour so no depth value
// is invented between a foreground and a background surface.
#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"

namespace stillslam {

class ImageUndistorter {
 public:
  explicit ImageUndistorter(const PinholeCamera& camera);

  [[nodiscard]] bool is_identity() const { return map_x_.empty(); }
  [[nodiscard]] cv::Mat undistort_intensity(const cv::Mat& image) const;
  [[nodiscard]] cv::Mat undistort_depth(const cv::Mat& depth) const;

 private:
  cv::Mat map_x_;
  cv::Mat map_y_;
};

}  // namespace stillslam
