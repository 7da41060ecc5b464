#pragma once
// Rotation helpers shared by SE3 and Sim3: exponential and logarithm maps of SO(3)
// with Taylor expansions near zero, and the left Jacobian used by the SE(3) maps.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stillslam {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// [v]x, the skew-symmetric matrix with hat(v) * w = v.cross(w).
Eigen::Matrix3d hat(const Eigen::Vector3d& v);

// Rotation by angle |phi| about phi / |phi|.
Eigen::Quaterniond so3_exp(const Eigen::Vector3d& phi);

// Inverse of so3_exp, with the angle in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Quaterniond& q);

// Left Jacobian of SO(3) and its inverse.
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi);

}  // namespace stillslam
