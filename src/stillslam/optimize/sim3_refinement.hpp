#pragma once
// Refinement of a loop's similarity transform by its reprojection errors in both keyframes
// (ORB-SLAM's Optimizer::OptimizeSim3, Mur-Artal et al. 2015 sec. VI-B): each matched pair
// contributes the error of point b mapped by S_a_b and projected into image a, and of point a
// mapped by S_a_b^-1 and projected into image b, each over its keypoint's sigma and under a Huber
// kernel of delta sqrt(chi2). The points stay fixed; only the 7 dof of S_a_b move. ORB-SLAM's
// schedule: 5 iterations, drop the pairs beyond the gate, 5 (10 when some were dropped) more.
#include <span>
#include <vector>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/solve/rigid_ransac.hpp"

namespace stillslam {

struct Sim3RefinementSettings {
  double chi2 = 10.0;  // ORB-SLAM's th2 for OptimizeSim3 (the Huber delta is its square root)
  int first_iterations = 5;
  int second_iterations = 5;
  int second_iterations_after_drop = 10;
};

struct Sim3RefinementResult {
  Sim3 S_a_b;
  std::vector<bool> inliers;  // per pair: inside the gate in both images after the refinement
  int inlier_count = 0;
};

// `inliers` picks the pairs to use (the RANSAC's consensus set).
Sim3RefinementResult refine_sim3(std::span<const solve::PointPairObservation> pairs,
                                 const std::vector<bool>& inliers, const PinholeCamera& camera_a,
                                 const PinholeCamera& camera_b, const Sim3& initial,
                                 const Sim3RefinementSettings& settings = {});

}  // namespace stillslam
