#pragma once
// SE(3) as a Ceres manifold with a 6-dof tangent, so that Ceres steps on the group instead of on
// 7 over-parametrised numbers.
//
// Ambient layout (7 doubles): [tx ty tz qx qy qz qw] (translation, then Eigen's quaternion
// coefficient order). Tangent: delta = [rho; phi] as SE3::exp. Plus(x, delta) = exp(delta) * x,
// a LEFT perturbation, as g2o's VertexSE3Expmap does for ORB-SLAM.
//
// Lifted Jacobians: cost functions on blocks with this manifold write their Jacobian with respect
// to the tangent delta (evaluated at delta = 0) into the first 6 of the 7 columns and zero the
// 7th; PlusJacobian is then [I6; 0], so Ceres' chain rule J_ambient * PlusJacobian returns exactly
// the tangent Jacobian. This saves differentiating through the quaternion and is what lets the
// reprojection and pose-graph residuals use closed-form Lie-group Jacobians.
#include <array>

#include <ceres/manifold.h>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

inline constexpr int kSe3AmbientSize = 7;
inline constexpr int kSe3TangentSize = 6;

using Se3Parameters = std::array<double, kSe3AmbientSize>;

[[nodiscard]] Se3Parameters to_parameters(const SE3& pose);
[[nodiscard]] SE3 se3_from_parameters(const double* parameters);

class Se3Manifold final : public ceres::Manifold {
 public:
  [[nodiscard]] int AmbientSize() const override { return kSe3AmbientSize; }
  [[nodiscard]] int TangentSize() const override { return kSe3TangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  // [I6; 0] (see the lifted-Jacobian convention above).
  bool PlusJacobian(const double* x, double* jacobian) const override;
  // log(y * x^-1), the inverse of Plus.
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  // [I6 0], consistent with PlusJacobian.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace stillslam
