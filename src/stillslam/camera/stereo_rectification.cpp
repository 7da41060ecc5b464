#include "stillslam/camera/stereo_rectification.hpp"

#include <cmath>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

bool finite_camera(const PinholeCamera& c) {
  const auto& d = c.distortion();
  return std::isfinite(c.fx()) && std::isfinite(c.fy()) && std::isfinite(c.cx()) &&
         std::isfinite(c.cy()) && std::isfinite(d.k1) && std::isfinite(d.k2) &&
         std::isfinite(d.p1) && std::isfinite(d.p2) && std::isfinite(d.k3) && c.fx() > 0.0 &&
         c.fy() > 0.0;
}

// A rectification that changes no pixel by more than this is skipped: remapping would only
// blur the images through interpolation.
constexpr double kIdentityTolerance = 1e-9;

bool is_identity(const cv::Mat& rotation) {
  return cv::norm(rotation, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) < kIdentityTolerance;
}

}  // namespace

StereoRectification StereoRectification::from_calibration(const StereoCalibration& calibration,
                                                          const std::string& source) {
  const PinholeCamera& left = calibration.left;
  const PinholeCamera& right = calibration.right;
  if (!finite_camera(left) || !finite_camera(right)) {
    throw Error(source,
                "stereo calibration: the intrinsics or distortion are not finite "
                "positive numbers");
  }
  if (left.width() != right.width() || left.height() != right.height()) {
    throw Error(source, fmt::format("stereo calibration: the cameras' images differ in size "
                                    "({}x{} and {}x{})",
                                    left.width(), left.height(), right.width(), right.height()));
  }
  const Eigen::Matrix4d left_from_right = calibration.left_from_right.matrix();
  if (!left_from_right.allFinite()) {
    throw Error(source, "stereo calibration: the transform between the cameras is not finite");
  }
  const Eigen::Vector3d baseline = calibration.left_from_right.translation();
  if (baseline.norm() < 1e-3) {
    throw Error(source, fmt::format("stereo calibration: the baseline is {:.6f} m; the cameras "
                                    "must be at least 1 mm apart",
                                    baseline.norm()));
  }
  if (std::abs(baseline.x()) < std::abs(baseline.y())) {
    throw Error(source,
                "stereo calibration: the cameras are above each other, not side by side "
                "(only horizontal stereo is supported)");
  }
  // OpenCV's R, T map points from the first camera into the second: T_c2_c1.
  const SE3 right_from_left = calibration.left_from_right.inverse();
  cv::Mat rotation;
  cv::Mat translation;
  cv::eigen2cv(right_from_left.rotation_matrix(), rotation);
  cv::eigen2cv(Eigen::Vector3d(right_from_left.translation()), translation);
  const cv::Size size(left.width(), left.height());
  cv::Mat r1, r2, p1, p2, q;
  // alpha = -1 (OpenCV's default scaling) and zero disparity at infinity, as ORB-SLAM3 does.
  cv::stereoRectify(left.intrinsic_matrix(), left.distortion().as_cv(), right.intrinsic_matrix(),
                    right.distortion().as_cv(), size, rotation, translation, r1, r2, p1, p2, q,
                    cv::CALIB_ZERO_DISPARITY, -1, size);

  StereoRectification result;
  const double fx = p1.at<double>(0, 0);
  result.camera_ = PinholeCamera(fx, p1.at<double>(1, 1), p1.at<double>(0, 2), p1.at<double>(1, 2),
                                 left.width(), left.height());
  // P2 = K [I | -b e_x]: its (0, 3) entry is -fx b.
  result.bf_ = -p2.at<double>(0, 3);
  if (!std::isfinite(result.bf_) || !(result.bf_ > 0.0)) {
    throw Error(source, fmt::format("stereo calibration: rectification gives bf = {}; the right "
                                    "camera must be to the right of the left one",
                                    result.bf_));
  }
  Eigen::Matrix3d rectified_from_left;
  cv::cv2eigen(r1, rectified_from_left);
  result.left_from_rectified_ = SE3(rectified_from_left.transpose(), Eigen::Vector3d::Zero());

  const cv::Mat new_left = result.camera_.intrinsic_matrix();
  const bool unchanged =
      left.distortion().is_zero() && right.distortion().is_zero() && is_identity(r1) &&
      is_identity(r2) &&
      cv::norm(new_left, left.intrinsic_matrix(), cv::NORM_INF) < kIdentityTolerance &&
      cv::norm(new_left, right.intrinsic_matrix(), cv::NORM_INF) < kIdentityTolerance;
  if (!unchanged) {
    cv::initUndistortRectifyMap(left.intrinsic_matrix(), left.distortion().as_cv(), r1, p1, size,
                                CV_32FC1, result.left_map_x_, result.left_map_y_);
    cv::initUndistortRectifyMap(right.intrinsic_matrix(), right.distortion().as_cv(), r2, p2, size,
                                CV_32FC1, result.right_map_x_, result.right_map_y_);
  }
  return result;
}

StereoRectification StereoRectification::already_rectified(const PinholeCamera& camera, double bf) {
  StereoRectification result;
  result.camera_ = PinholeCamera(camera.fx(), camera.fy(), camera.cx(), camera.cy(), camera.width(),
                                 camera.height());
  result.bf_ = bf;
  return result;
}

std::pair<cv::Mat, cv::Mat> StereoRectification::rectify(const cv::Mat& left,
                                                         const cv::Mat& right) const {
  if (!remaps()) {
    return {left, right};
  }
  std::pair<cv::Mat, cv::Mat> rectified;
  cv::remap(left, rectified.first, left_map_x_, left_map_y_, cv::INTER_LINEAR);
  cv::remap(right, rectified.second, right_map_x_, right_map_y_, cv::INTER_LINEAR);
  return rectified;
}

}  // namespace stillslam
