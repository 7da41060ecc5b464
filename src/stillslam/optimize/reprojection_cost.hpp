#pragma once
// Ceres residual of one point observation in one keyframe, with analytic Jacobians.
// Parameter blocks: the keyframe's T_camera_world (7, Se3Manifold, lifted Jacobian) and the
// point in world coordinates (3). Residual: sqrt(weight * inv_sigma2) * (projected - measured),
// so its squared norm is weight * chi2; the robust kernel is scaled to match (see
// make_reprojection_loss) and thus still switches at the unweighted chi-square threshold.
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/sized_cost_function.h>

#include "stillslam/optimize/reprojection.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam {

template <int kDim>
class ReprojectionCost final : public ceres::SizedCostFunction<kDim, kSe3AmbientSize, 3> {
 public:
  ReprojectionCost(const ProjectionIntrinsics& intrinsics, const KeypointMeasurement& measurement);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ProjectionIntrinsics intrinsics_;
  ErrorVector<kDim> measured_;
  double sqrt_information_;
};

using MonoReprojectionCost = ReprojectionCost<2>;
using StereoReprojectionCost = ReprojectionCost<3>;

// A mono or stereo-like cost for the measurement.
[[nodiscard]] std::unique_ptr<ceres::CostFunction> make_reprojection_cost(
    const ProjectionIntrinsics& intrinsics, const KeypointMeasurement& measurement);

// Huber kernel with threshold delta^2 = chi2_threshold on the unweighted chi-square: for a
// residual whose squared norm is s = weight * chi2, Huber(s; a^2 = weight * delta^2) equals
// weight * Huber(chi2; delta^2), so the weight scales the cost without moving the switch point.
[[nodiscard]] std::unique_ptr<ceres::LossFunction> make_reprojection_loss(
    const KeypointMeasurement& measurement, double chi2_threshold);

}  // namespace stillslam
