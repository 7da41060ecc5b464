#pragma once
// Pose-only optimisation of one frame against fixed map points (ORB-SLAM2's
// Optimizer::PoseOptimization): a few rounds of Levenberg-Marquardt on T_camera_world with a
// Huber kernel; after each round every observation is re-classified by its chi-square, and the
// outliers sit out the next round. The kernel is dropped for the last round(s) as in ORB-SLAM2.
//
// Hand-written Gauss-Newton/LM on the 6x6 normal equations rather than Ceres: the problem has
// one 6-dof block, so Ceres' per-solve set-up dominates (bench/optimize_bench.cpp measures both).
#include <span>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/reprojection.hpp"

namespace stillslam {

// One frame keypoint matched to a map point.
struct PoseObservation {
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  KeypointMeasurement measurement;
  // In: observations already known to be outliers start excluded (they are re-tested after the
  // first round). Out: the final classification.
  bool is_outlier = false;
};

struct PoseOptimizerSettings {
  int rounds = 4;                 // ORB-SLAM2: 4 rounds ...
  int iterations_per_round = 10;  // ... of 10 iterations each
  int robust_rounds = 3;  // rounds using the Huber kernel; later ones use plain least squares
  double chi2_mono = kChi2Mono95;
  double chi2_stereo = kChi2Stereo95;
  // ORB-SLAM2 restarts every round from the initial pose, so a round that outliers dragged off
  // does not seed the next one.
  bool restart_each_round = true;
  int min_inliers = 10;      // stop early when fewer inliers remain (ORB-SLAM2: 10 edges)
  int min_observations = 3;  // fewer: the pose is left as it is and nothing is classified
};

struct PoseOptimizationResult {
  SE3 T_camera_world;
  int inlier_count = 0;  // observations with is_outlier == false on return
  int rounds_run = 0;
};

// Optimises T_camera_world; the observations' is_outlier flags are read and rewritten.
[[nodiscard]] PoseOptimizationResult optimize_pose(const SE3& initial_T_camera_world,
                                                   const PinholeCamera& camera, double bf,
                                                   std::span<PoseObservation> observations,
                                                   const PoseOptimizerSettings& settings = {});

}  // namespace stillslam
