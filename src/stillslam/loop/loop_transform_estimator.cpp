#include "stillslam/loop/loop_transform_estimator.hpp"

#include "stillslam/optimize/sim3_refinement.hpp"

namespace stillslam {

std::optional<LoopTransform> LoopTransformEstimator::estimate(
    std::span<const solve::PointPairObservation> pairs, const PinholeCamera& camera_a,
    const PinholeCamera& camera_b) const {
  solve::RigidSettings ransac;
  ransac.ransac.min_inliers = settings_.min_ransac_inliers;
  ransac.estimate_scale = settings_.estimate_scale;
  solve::RigidResult found = solve::estimate_transform_ransac(pairs, camera_a, camera_b, ransac);
  if (!found.valid) {
    return std::nullopt;
  }
  if (!settings_.estimate_scale) {
    return LoopTransform{found.S_a_b, std::move(found.inliers)};
  }
  const Sim3RefinementResult refined =
      refine_sim3(pairs, found.inliers, camera_a, camera_b, found.S_a_b, settings_.sim3_refinement);
  if (refined.inlier_count < settings_.min_ransac_inliers) {
    return std::nullopt;
  }
  return LoopTransform{refined.S_a_b, refined.inliers};
}

}  // namespace stillslam
