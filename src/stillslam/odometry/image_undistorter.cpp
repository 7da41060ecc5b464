#include "stillslam/odometry/image_undistorter.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace stillslam {

ImageUndistorter::ImageUndistorter(const PinholeCamera& camera) {
  if (camera.distortion().is_zero()) {
    return;
  }
  // The undistorted image keeps the same intrinsics, so downstream code uses one camera matrix.
  const cv::Mat k = camera.intrinsic_matrix();
  cv::initUndistortRectifyMap(k, camera.distortion().as_cv(), cv::Mat(), k,
                              cv::Size(camera.width(), camera.height()), CV_32FC1, map_x_, map_y_);
}

cv::Mat ImageUndistorter::undistort_intensity(const cv::Mat& image) const {
  if (is_identity()) {
    return image;
  }
  cv::Mat out;
  cv::remap(image, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

cv::Mat ImageUndistorter::undistort_depth(const cv::Mat& depth) const {
  if (is_identity()) {
    return depth;
  }
  cv::Mat out;
  cv::remap(depth, out, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace stillslam
