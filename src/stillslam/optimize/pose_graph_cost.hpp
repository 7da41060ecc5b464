#pragma once
// Ceres residual of one SE(3) pose-graph edge: L^T log(T_ij^-1 T_wi^-1 T_wj), Omega = L L^T.
// Both parameter blocks are T_world_camera in Se3Manifold layout (lifted Jacobians).
// With E = T_ij^-1 T_wi^-1 T_wj and r = log(E), left perturbations give
//   T_wj <- exp(d) T_wj:  E <- E exp(Ad(T_wj^-1) d)   =>  dr/dd_j =  J_r(r)^-1 Ad(T_wj^-1)
//   T_wi <- exp(d) T_wi:  E <- E exp(-Ad(T_wj^-1) d)  =>  dr/dd_i = -J_r(r)^-1 Ad(T_wj^-1)
#include <ceres/sized_cost_function.h>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam {

class Se3EdgeCost final : public ceres::SizedCostFunction<6, kSe3AmbientSize, kSe3AmbientSize> {
 public:
  // sqrt_information_transpose = L^T where information = L L^T.
  Se3EdgeCost(const SE3& T_from_to, const Matrix6d& sqrt_information_transpose)
      : T_to_from_measured_(T_from_to.inverse()), sqrt_information_(sqrt_information_transpose) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  SE3 T_to_from_measured_;
  Matrix6d sqrt_information_;
};

}  // namespace stillslam
