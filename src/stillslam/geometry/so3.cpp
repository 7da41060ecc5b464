#include "stillslam/geometry/so3.hpp"

#include <cmath>

namespace stillslam {
namespace {
constexpr double kSmallAngle = 1e-10;
}

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond so3_exp(const Eigen::Vector3d& phi) {
  const double theta_sq = phi.squaredNorm();
  const double theta = std::sqrt(theta_sq);
  double real = 0.0;
  double imag_factor = 0.0;
  if (theta < 1e-5) {
    // sin(t/2)/t and cos(t/2) to fourth order.
    real = 1.0 - theta_sq / 8.0 + theta_sq * theta_sq / 384.0;
    imag_factor = 0.5 - theta_sq / 48.0 + theta_sq * theta_sq / 3840.0;
  } else {
    real = std::cos(0.5 * theta);
    imag_factor = std::sin(0.5 * theta) / theta;
  }
  Eigen::Quaterniond q(real, imag_factor * phi.x(), imag_factor * phi.y(), imag_factor * phi.z());
  q.normalize();
  return q;
}

Eigen::Vector3d so3_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) {
    q.coeffs() = -q.coeffs();  // same rotation, angle in [0, pi]
  }
  const Eigen::Vector3d imag = q.vec();
  const double imag_norm = imag.norm();
  if (imag_norm < kSmallAngle) {
    return 2.0 * imag / q.w();
  }
  const double theta = 2.0 * std::atan2(imag_norm, q.w());
  return theta * imag / imag_norm;
}

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d phi_hat = hat(phi);
  if (theta < 1e-5) {
    return Eigen::Matrix3d::Identity() + 0.5 * phi_hat + phi_hat * phi_hat / 6.0;
  }
  const double theta_sq = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / theta_sq * phi_hat +
         (theta - std::sin(theta)) / (theta_sq * theta) * phi_hat * phi_hat;
}

Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d phi_hat = hat(phi);
  if (theta < 1e-5) {
    return Eigen::Matrix3d::Identity() - 0.5 * phi_hat + phi_hat * phi_hat / 12.0;
  }
  const double half = 0.5 * theta;
  const double cot_term = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * phi_hat + cot_term * phi_hat * phi_hat;
}

}  // namespace stillslam
