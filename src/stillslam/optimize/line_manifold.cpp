#include "stillslam/optimize/line_manifold.hpp"

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/LU>

namespace stillslam {

LineParameters to_parameters(const PluckerLine& line) {
  const double scale = line.direction().norm();
  const Eigen::Vector3d n = line.moment() / scale;
  const Eigen::Vector3d v = line.direction() / scale;
  return {n.x(), n.y(), n.z(), v.x(), v.y(), v.z()};
}

PluckerLine line_from_parameters(const double* parameters) {
  return {Eigen::Vector3d(parameters[0], parameters[1], parameters[2]),
          Eigen::Vector3d(parameters[3], parameters[4], parameters[5])};
}

bool OrthonormalLineManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  const Eigen::Map<const Vector4d> step(delta);
  const LineParameters result =
      to_parameters(OrthonormalLine::from_plucker(line_from_parameters(x)).plus(step).to_plucker());
  std::copy(result.begin(), result.end(), x_plus_delta);
  return true;
}

bool OrthonormalLineManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kLineAmbientSize, kLineTangentSize, Eigen::RowMajor>> j(
      jacobian);
  j = OrthonormalLine::from_plucker(line_from_parameters(x)).plucker_jacobian();
  return true;
}

bool OrthonormalLineManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vector4d> result(y_minus_x);
  result = OrthonormalLine::from_plucker(line_from_parameters(x))
               .minus(OrthonormalLine::from_plucker(line_from_parameters(y)));
  return true;
}

bool OrthonormalLineManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Matrix<double, 6, 4> plus =
      OrthonormalLine::from_plucker(line_from_parameters(x)).plucker_jacobian();
  Eigen::Map<Eigen::Matrix<double, kLineTangentSize, kLineAmbientSize, Eigen::RowMajor>> j(
      jacobian);
  j = (plus.transpose() * plus).inverse() * plus.transpose();
  return true;
}

}  // namespace stillslam
