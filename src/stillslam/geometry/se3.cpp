#include "stillslam/geometry/se3.hpp"

#include <Eigen/SVD>

namespace stillslam {

SE3::SE3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
    : rotation_(Eigen::Quaterniond(rotation).normalized()), translation_(translation) {}

SE3 SE3::from_matrix(const Eigen::Matrix4d& matrix) {
  // Project the rotation block onto SO(3) so slightly non-orthonormal input stays valid.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(matrix.topLeftCorner<3, 3>(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
  if (rotation.determinant() < 0.0) {
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    flip(2, 2) = -1.0;
    rotation = svd.matrixU() * flip * svd.matrixV().transpose();
  }
  return SE3(rotation, matrix.topRightCorner<3, 1>());
}

SE3 SE3::exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(so3_exp(phi), so3_left_jacobian(phi) * rho);
}

Vector6d SE3::log() const {
  const Eigen::Vector3d phi = so3_log(rotation_);
  Vector6d xi;
  xi.head<3>() = so3_left_jacobian_inverse(phi) * translation_;
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation_matrix();
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

Eigen::Matrix<double, 3, 4> SE3::matrix3x4() const {
  return matrix().topRows<3>();
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond inverse_rotation = rotation_.conjugate();
  return SE3(inverse_rotation, -(inverse_rotation * translation_));
}

SE3 SE3::operator*(const SE3& other) const {
  return SE3(rotation_ * other.rotation_, rotation_ * other.translation_ + translation_);
}

double SE3::rotation_angle() const {
  return so3_log(rotation_).norm();
}

Eigen::Matrix4d Sim3::matrix() const {
  Eigen::Matrix4d m = rigid_.matrix();
  m.topLeftCorner<3, 3>() *= scale_;
  return m;
}

Sim3 Sim3::inverse() const {
  const Eigen::Quaterniond inverse_rotation = rigid_.rotation().conjugate();
  const double inverse_scale = 1.0 / scale_;
  return Sim3(inverse_scale,
              SE3(inverse_rotation, -(inverse_scale * (inverse_rotation * rigid_.translation()))));
}

Sim3 Sim3::operator*(const Sim3& other) const {
  return Sim3(scale_ * other.scale_, SE3(rigid_.rotation() * other.rigid_.rotation(),
                                         scale_ * (rigid_.rotation() * other.rigid_.translation()) +
                                             rigid_.translation()));
}

Matrix6d se3_adjoint(const SE3& transform) {
  const Eigen::Matrix3d rotation = transform.rotation_matrix();
  Matrix6d adjoint = Matrix6d::Zero();
  adjoint.topLeftCorner<3, 3>() = rotation;
  adjoint.topRightCorner<3, 3>() = hat(transform.translation()) * rotation;
  adjoint.bottomRightCorner<3, 3>() = rotation;
  return adjoint;
}

}  // namespace stillslam
