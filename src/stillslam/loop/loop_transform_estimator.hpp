#pragma once
// The transform between a keyframe and its loop candidate from their matched landmarks, of the
// kind the sensor calls for (ORB-SLAM sec. VI-B): RGB-D and stereo observe the scale, so a rigid
// transform (Horn's closed form with the scale fixed to 1) by RANSAC; a monocular map's scale
// drifts, so a similarity (Horn's closed form with scale, RANSAC), then refined by its
// reprojection errors in both keyframes (optimize/sim3_refinement).
#include <optional>
#include <span>
#include <vector>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/solve/rigid_ransac.hpp"

namespace stillslam {

struct LoopTransform {
  Sim3 S_a_b;                 // p_a = S_a_b p_b; scale exactly 1 for the rigid kind
  std::vector<bool> inliers;  // per pair
};

class LoopTransformEstimator {
 public:
  explicit LoopTransformEstimator(const LoopSettings& settings) : settings_(settings) {}

  [[nodiscard]] bool estimates_scale() const { return settings_.estimate_scale; }
  // Nothing when no transform gathers min_ransac_inliers pairs (after the refinement, for Sim(3)).
  [[nodiscard]] std::optional<LoopTransform> estimate(
      std::span<const solve::PointPairObservation> pairs, const PinholeCamera& camera_a,
      const PinholeCamera& camera_b) const;

 private:
  const LoopSettings& settings_;
};

}  // namespace stillslam
