#pragma once
// SE(3) Jacobians for the pose-graph residuals, tangent order [rho; phi] as SE3::exp.
// Formulas: T. Barfoot, "State Estimation for Robotics" (2017), section 7.1.5 (eqs 7.83-7.86):
// J_l(xi) = [[J_l(phi), Q(rho, phi)], [0, J_l(phi)]], and J_r(xi) = J_l(-xi).
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

// Q(rho, phi) of Barfoot's eq 7.86 (the off-diagonal block of the left Jacobian).
[[nodiscard]] Eigen::Matrix3d se3_left_jacobian_q(const Vector6d& xi);

// J_l(xi)^-1 = [[J^-1, -J^-1 Q J^-1], [0, J^-1]], J = J_l(phi) of SO(3).
[[nodiscard]] Matrix6d se3_left_jacobian_inverse(const Vector6d& xi);

// J_r(xi)^-1 = J_l(-xi)^-1: log(exp(xi) exp(eps)) = xi + J_r(xi)^-1 eps + O(eps^2).
[[nodiscard]] Matrix6d se3_right_jacobian_inverse(const Vector6d& xi);

}  // namespace stillslam
