#pragma once
// Sim(3) as Ceres parameters, shared by the Sim(3) refinement of a loop transform and the
// scale-drift-aware pose graph (Strasdat et al., "Scale Drift-Aware Large Scale Monocular SLAM",
// RSS 2010; ORB-SLAM sec. VI).
//
// Layout (8 doubles): [qx qy qz qw tx ty tz log_s]: Eigen's quaternion coefficient order, then the
// translation, then the logarithm of the scale (keeps s > 0 without a bound). The manifold is the
// product of Ceres' Eigen quaternion manifold (3 dof) and the Euclidean rest (4 dof): 7 dof.
// S * p = s R p + t. The templated helpers compose such transforms inside autodiff costs.
#include <array>
#include <cmath>

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/rotation.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

inline constexpr int kSim3ParameterSize = 8;
using Sim3Parameters = std::array<double, kSim3ParameterSize>;
using Sim3Manifold =
    ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<4>>;

[[nodiscard]] inline Sim3Parameters to_parameters(const Sim3& transform) {
  const Eigen::Quaterniond& q = transform.rotation();
  const Eigen::Vector3d& t = transform.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z(), std::log(transform.scale())};
}

[[nodiscard]] inline Sim3 sim3_from_parameters(const double* p) {
  const Eigen::Quaterniond q(p[3], p[0], p[1], p[2]);
  return {std::exp(p[7]), SE3(q, Eigen::Vector3d(p[4], p[5], p[6]))};
}

// A Sim(3) of any scalar type (double or ceres::Jet) read from the parameter layout.
template <typename T>
struct Sim3Of {
  Eigen::Quaternion<T> rotation;
  Eigen::Matrix<T, 3, 1> translation;
  T log_scale;

  static Sim3Of from(const T* p) {
    return {Eigen::Quaternion<T>(p[3], p[0], p[1], p[2]), Eigen::Matrix<T, 3, 1>(p[4], p[5], p[6]),
            p[7]};
  }
  static Sim3Of from(const Sim3& s) {
    const Eigen::Quaterniond& q = s.rotation();
    return {Eigen::Quaternion<T>(T(q.w()), T(q.x()), T(q.y()), T(q.z())),
            s.translation().template cast<T>(), T(std::log(s.scale()))};
  }

  [[nodiscard]] Eigen::Matrix<T, 3, 1> operator*(const Eigen::Matrix<T, 3, 1>& p) const {
    using std::exp;
    return exp(log_scale) * (rotation * p) + translation;
  }
  [[nodiscard]] Sim3Of operator*(const Sim3Of& other) const {
    using std::exp;
    return {rotation * other.rotation,
            exp(log_scale) * (rotation * other.translation) + translation,
            log_scale + other.log_scale};
  }
  [[nodiscard]] Sim3Of inverse() const {
    using std::exp;
    const Eigen::Quaternion<T> inverse_rotation = rotation.conjugate();
    return {inverse_rotation, -(exp(-log_scale) * (inverse_rotation * translation)), -log_scale};
  }
  // A 7-vector that is zero exactly at the identity: [t; angle-axis(R); log s]. It is the
  // Sim(3) logarithm to first order (the exact one also passes t through V^-1); as a residual
  // it has the same minimum and, near it, the same curvature.
  void error_vector(T* residual) const {
    const Eigen::Quaternion<T> q = rotation.normalized();
    const T wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    residual[0] = translation.x();
    residual[1] = translation.y();
    residual[2] = translation.z();
    ceres::QuaternionToAngleAxis(wxyz, residual + 3);
    residual[6] = log_scale;
  }
};

}  // namespace stillslam
