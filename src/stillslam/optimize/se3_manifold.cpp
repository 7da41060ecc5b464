#include "stillslam/optimize/se3_manifold.hpp"

#include <algorithm>

#include <Eigen/Core>

namespace stillslam {

Se3Parameters to_parameters(const SE3& pose) {
  const Eigen::Vector3d& t = pose.translation();
  const Eigen::Quaterniond& q = pose.rotation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

SE3 se3_from_parameters(const double* parameters) {
  const Eigen::Quaterniond rotation(parameters[6], parameters[3], parameters[4], parameters[5]);
  return SE3(rotation, Eigen::Vector3d(parameters[0], parameters[1], parameters[2]));
}

bool Se3Manifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Vector6d> tangent(delta);
  const Se3Parameters result = to_parameters(SE3::exp(tangent) * se3_from_parameters(x));
  std::copy(result.begin(), result.end(), x_plus_delta);
  return true;
}

bool Se3Manifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kSe3AmbientSize, kSe3TangentSize, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.topRows<kSe3TangentSize>().setIdentity();
  return true;
}

bool Se3Manifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vector6d> result(y_minus_x);
  result = (se3_from_parameters(y) * se3_from_parameters(x).inverse()).log();
  return true;
}

bool Se3Manifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kSe3TangentSize, kSe3AmbientSize, Eigen::RowMajor>> j(jacobian);
  j.setZero();
  j.leftCols<kSe3TangentSize>().setIdentity();
  return true;
}

}  // namespace stillslam
