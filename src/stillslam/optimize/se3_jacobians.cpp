#include "stillslam/optimize/se3_jacobians.hpp"

#include <cmath>

namespace stillslam {

Eigen::Matrix3d se3_left_jacobian_q(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const Eigen::Matrix3d rho_hat = hat(rho);
  const Eigen::Matrix3d phi_hat = hat(phi);
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  // Coefficients of eq 7.86; below the threshold their Taylor series, since the closed forms
  // cancel catastrophically near zero.
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  if (theta < 1e-2) {
    a = 1.0 / 6.0 - theta2 / 120.0;
    b = 1.0 / 24.0 - theta2 / 720.0;
    c = 1.0 / 120.0 - theta2 / 2520.0;
  } else {
    const double s = std::sin(theta);
    const double co = std::cos(theta);
    const double theta4 = theta2 * theta2;
    a = (theta - s) / (theta2 * theta);
    b = (theta2 + 2.0 * co - 2.0) / (2.0 * theta4);
    c = (2.0 * theta - 3.0 * s + theta * co) / (2.0 * theta4 * theta);
  }
  const Eigen::Matrix3d phi_rho = phi_hat * rho_hat;
  const Eigen::Matrix3d rho_phi = rho_hat * phi_hat;
  const Eigen::Matrix3d phi_rho_phi = phi_rho * phi_hat;
  return 0.5 * rho_hat + a * (phi_rho + rho_phi + phi_rho_phi) +
         b * (phi_hat * phi_rho + rho_phi * phi_hat - 3.0 * phi_rho_phi) +
         c * (phi_rho_phi * phi_hat + phi_hat * phi_rho_phi);
}

Matrix6d se3_left_jacobian_inverse(const Vector6d& xi) {
  const Eigen::Matrix3d so3_inverse = so3_left_jacobian_inverse(xi.tail<3>());
  Matrix6d inverse = Matrix6d::Zero();
  inverse.topLeftCorner<3, 3>() = so3_inverse;
  inverse.topRightCorner<3, 3>() = -so3_inverse * se3_left_jacobian_q(xi) * so3_inverse;
  inverse.bottomRightCorner<3, 3>() = so3_inverse;
  return inverse;
}

Matrix6d se3_right_jacobian_inverse(const Vector6d& xi) {
  return se3_left_jacobian_inverse(-xi);
}

}  // namespace stillslam
