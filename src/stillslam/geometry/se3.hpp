#pragma once
// The one rigid-transform type used everywhere in stillslam.
// Convention: T_a_b maps points from frame b into frame a (p_a = T_a_b * p_b);
// a camera pose "camera-to-world" is T_world_camera.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {

class SE3 {
 public:
  SE3() : rotation_(Eigen::Quaterniond::Identity()), translation_(Eigen::Vector3d::Zero()) {}
  SE3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
      : rotation_(rotation.normalized()), translation_(translation) {}
  SE3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

  static SE3 identity() { return SE3(); }
  // From a 4x4 homogeneous matrix; the rotation block is re-orthonormalised.
  static SE3 from_matrix(const Eigen::Matrix4d& matrix);
  // Tangent vector xi = [rho; phi] (translation part first).
  static SE3 exp(const Vector6d& xi);

  [[nodiscard]] Vector6d log() const;
  [[nodiscard]] const Eigen::Quaterniond& rotation() const { return rotation_; }
  [[nodiscard]] Eigen::Matrix3d rotation_matrix() const { return rotation_.toRotationMatrix(); }
  [[nodiscard]] const Eigen::Vector3d& translation() const { return translation_; }
  [[nodiscard]] Eigen::Matrix4d matrix() const;
  [[nodiscard]] Eigen::Matrix<double, 3, 4> matrix3x4() const;

  [[nodiscard]] SE3 inverse() const;
  SE3 operator*(const SE3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation_ * point + translation_;
  }

  // Rotation angle in radians, in [0, pi].
  [[nodiscard]] double rotation_angle() const;

  void set_rotation(const Eigen::Quaterniond& rotation) { rotation_ = rotation.normalized(); }
  void set_translation(const Eigen::Vector3d& translation) { translation_ = translation; }

 private:
  Eigen::Quaterniond rotation_;
  Eigen::Vector3d translation_;
};

// Ad(T) with exp(Ad(T) xi) = T exp(xi) T^-1: [[R, [t]x R], [0, R]]. The same matrix moves
// Plücker lines [n; v] between frames (YPL-SLAM eq 6, geometry/plucker_line.hpp).
[[nodiscard]] Matrix6d se3_adjoint(const SE3& transform);

// A similarity transform p' = s R p + t (monocular alignment, loop closing in Sim(3)).
class Sim3 {
 public:
  Sim3() = default;
  Sim3(double scale, const SE3& rigid) : scale_(scale), rigid_(rigid) {}

  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] const Eigen::Quaterniond& rotation() const { return rigid_.rotation(); }
  [[nodiscard]] const Eigen::Vector3d& translation() const { return rigid_.translation(); }
  [[nodiscard]] const SE3& rigid() const { return rigid_; }
  [[nodiscard]] Eigen::Matrix4d matrix() const;

  [[nodiscard]] Sim3 inverse() const;
  Sim3 operator*(const Sim3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return scale_ * (rigid_.rotation() * point) + rigid_.translation();
  }

 private:
  double scale_ = 1.0;
  SE3 rigid_;
};

}  // namespace stillslam
