#pragma once
// Pinhole camera with the Brown–Conrady (OpenCV / ORB-SLAM) radial-tangential distortion.
// Keypoints are undistorted once on extraction, so projection here is the ideal pinhole;
// the distortion coefficients travel with the camera for undistorting pixels and images.
#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace stillslam {

struct RadialTangentialDistortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  [[nodiscard]] bool is_zero() const {
    return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0;
  }
  // In OpenCV's order (k1, k2, p1, p2, k3), 1x5 CV_64F.
  [[nodiscard]] cv::Mat as_cv() const;
  // Brown–Conrady applied to normalised (ideal) image coordinates, as cv::projectPoints does.
  [[nodiscard]] Eigen::Vector2d distort(const Eigen::Vector2d& normalised) const;
};

class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(double fx, double fy, double cx, double cy, int width, int height,
                RadialTangentialDistortion distortion = {});

  [[nodiscard]] double fx() const { return fx_; }
  [[nodiscard]] double fy() const { return fy_; }
  [[nodiscard]] double cx() const { return cx_; }
  [[nodiscard]] double cy() const { return cy_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const RadialTangentialDistortion& distortion() const { return distortion_; }

  // Ideal pinhole projection of a point in the camera frame (z > 0 is the caller's check).
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& point_camera) const {
    return {fx_ * point_camera.x() / point_camera.z() + cx_,
            fy_ * point_camera.y() / point_camera.z() + cy_};
  }
  // Back-projection of an (undistorted) pixel at metric depth z.
  [[nodiscard]] Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth) const {
    return {(pixel.x() - cx_) * depth / fx_, (pixel.y() - cy_) * depth / fy_, depth};
  }
  [[nodiscard]] bool is_inside(const Eigen::Vector2d& pixel, double border = 0.0) const {
    return pixel.x() >= border && pixel.y() >= border && pixel.x() < width_ - border &&
           pixel.y() < height_ - border;
  }

  // 3x3 CV_64F intrinsic matrix.
  [[nodiscard]] cv::Mat intrinsic_matrix() const;
  [[nodiscard]] Eigen::Matrix3d intrinsic_matrix_eigen() const;

 private:
  double fx_ = 1.0;
  double fy_ = 1.0;
  double cx_ = 0.0;
  double cy_ = 0.0;
  int width_ = 0;
  int height_ = 0;
  RadialTangentialDistortion distortion_;
};

}  // namespace stillslam
