#include "stillslam/camera/pinhole_camera.hpp"

namespace stillslam {

Eigen::Vector2d RadialTangentialDistortion::distort(const Eigen::Vector2d& normalised) const {
  const double x = normalised.x();
  const double y = normalised.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

cv::Mat RadialTangentialDistortion::as_cv() const {
  return (cv::Mat_<double>(1, 5) << k1, k2, p1, p2, k3);
}

PinholeCamera::PinholeCamera(double fx, double fy, double cx, double cy, int width, int height,
                             RadialTangentialDistortion distortion)
    : fx_(fx), fy_(fy), cx_(cx), cy_(cy), width_(width), height_(height), distortion_(distortion) {}

cv::Mat PinholeCamera::intrinsic_matrix() const {
  return (cv::Mat_<double>(3, 3) << fx_, 0.0, cx_, 0.0, fy_, cy_, 0.0, 0.0, 1.0);
}

Eigen::Matrix3d PinholeCamera::intrinsic_matrix_eigen() const {
  Eigen::Matrix3d k;
  k << fx_, 0.0, cx_, 0.0, fy_, cy_, 0.0, 0.0, 1.0;
  return k;
}

}  // namespace stillslam
