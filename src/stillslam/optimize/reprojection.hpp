#pragma once
// Point reprojection model shared by every optimiser: ideal pinhole projection of a point in the
// camera frame plus ORB-SLAM2's "stereo-like" right-image coordinate u_r = u - bf / z for RGB-D
// and stereo keypoints. Errors are e = projected - measured; the analytic Jacobians below are the
// ones ORB-SLAM2's g2o edges use (EdgeSE3ProjectXYZ / EdgeStereoSE3ProjectXYZ), written for a
// left perturbation of T_camera_world: T <- exp(delta) T, delta = [rho; phi].
#include <optional>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/so3.hpp"

namespace stillslam {

// Chi-square 95 % quantiles that classify an observation as an outlier (ORB-SLAM2).
inline constexpr double kChi2Mono95 = 5.991;    // 2 degrees of freedom: (u, v)
inline constexpr double kChi2Stereo95 = 7.815;  // 3 degrees of freedom: (u, v, u_right)

// What one keypoint measured of one 3-D point.
struct KeypointMeasurement {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // undistorted (u, v)
  std::optional<double> u_right;                    // stereo-like: u - bf / depth
  double inv_sigma2 = 1.0;  // 1 / sigma^2, sigma = scale_factor^octave of the keypoint's level
  // Cost weight lambda (YPL-SLAM weighs point and line reprojection errors by lambda_p and
  // lambda_l). It scales the observation's cost only; the chi-square outlier tests stay on the
  // unweighted error, whose distribution they assume.
  double weight = 1.0;

  [[nodiscard]] bool is_stereo() const { return u_right.has_value(); }
  [[nodiscard]] int dimension() const { return is_stereo() ? 3 : 2; }
};

// Intrinsics the reprojection needs: ideal pinhole plus the virtual baseline bf = baseline * fx.
struct ProjectionIntrinsics {
  double fx = 1.0;
  double fy = 1.0;
  double cx = 0.0;
  double cy = 0.0;
  double bf = 0.0;

  ProjectionIntrinsics() = default;
  ProjectionIntrinsics(const PinholeCamera& camera, double baseline_times_fx)
      : fx(camera.fx()), fy(camera.fy()), cx(camera.cx()), cy(camera.cy()), bf(baseline_times_fx) {}
};

// Depth below which a point counts as behind the camera (ORB-SLAM's isDepthPositive is z > 0).
inline constexpr double kMinPositiveDepth = 1e-6;

template <int kDim>
using ErrorVector = Eigen::Matrix<double, kDim, 1>;

// The measurement as a kDim vector: (u, v) or (u, v, u_right).
template <int kDim>
[[nodiscard]] inline ErrorVector<kDim> measured_vector(const KeypointMeasurement& measurement) {
  static_assert(kDim == 2 || kDim == 3);
  ErrorVector<kDim> z;
  z(0) = measurement.pixel.x();
  z(1) = measurement.pixel.y();
  if constexpr (kDim == 3) {
    z(2) = measurement.u_right.value_or(0.0);
  }
  return z;
}

// Projection of a camera-frame point (z > 0 is the caller's check).
template <int kDim>
[[nodiscard]] inline ErrorVector<kDim> project_point(const ProjectionIntrinsics& k,
                                                     const Eigen::Vector3d& p) {
  static_assert(kDim == 2 || kDim == 3);
  const double inv_z = 1.0 / p.z();
  ErrorVector<kDim> projected;
  projected(0) = k.fx * p.x() * inv_z + k.cx;
  projected(1) = k.fy * p.y() * inv_z + k.cy;
  if constexpr (kDim == 3) {
    projected(2) = projected(0) - k.bf * inv_z;
  }
  return projected;
}

// d(projection) / d(camera-frame point).
template <int kDim>
[[nodiscard]] inline Eigen::Matrix<double, kDim, 3> projection_jacobian(
    const ProjectionIntrinsics& k, const Eigen::Vector3d& p) {
  const double inv_z = 1.0 / p.z();
  const double inv_z2 = inv_z * inv_z;
  Eigen::Matrix<double, kDim, 3> jacobian;
  jacobian(0, 0) = k.fx * inv_z;
  jacobian(0, 1) = 0.0;
  jacobian(0, 2) = -k.fx * p.x() * inv_z2;
  jacobian(1, 0) = 0.0;
  jacobian(1, 1) = k.fy * inv_z;
  jacobian(1, 2) = -k.fy * p.y() * inv_z2;
  if constexpr (kDim == 3) {
    jacobian(2, 0) = jacobian(0, 0);
    jacobian(2, 1) = 0.0;
    jacobian(2, 2) = jacobian(0, 2) + k.bf * inv_z2;
  }
  return jacobian;
}

// d(p_camera) / d(delta) for p_camera = exp(delta) T p_world at delta = 0: [I, -[p_camera]x].
[[nodiscard]] inline Eigen::Matrix<double, 3, 6> camera_point_pose_jacobian(
    const Eigen::Vector3d& point_camera) {
  Eigen::Matrix<double, 3, 6> jacobian;
  jacobian.leftCols<3>().setIdentity();
  jacobian.rightCols<3>() = -hat(point_camera);
  return jacobian;
}

// Unweighted chi-square e^T (inv_sigma2 I) e of one observation at camera-frame point p, or
// nullopt when p is behind the camera (such an observation is an outlier by definition).
[[nodiscard]] inline std::optional<double> reprojection_chi2(const ProjectionIntrinsics& k,
                                                             const Eigen::Vector3d& point_camera,
                                                             const KeypointMeasurement& m) {
  if (point_camera.z() <= kMinPositiveDepth) {
    return std::nullopt;
  }
  if (m.is_stereo()) {
    return m.inv_sigma2 * (project_point<3>(k, point_camera) - measured_vector<3>(m)).squaredNorm();
  }
  return m.inv_sigma2 * (project_point<2>(k, point_camera) - measured_vector<2>(m)).squaredNorm();
}

// The chi-square threshold of an observation of this kind.
[[nodiscard]] inline double chi2_threshold(const KeypointMeasurement& m, double chi2_mono,
                                           double chi2_stereo) {
  return m.is_stereo() ? chi2_stereo : chi2_mono;
}

}  // namespace stillslam
