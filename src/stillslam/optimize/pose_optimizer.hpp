#pragma once
// Pose-only optimisation of one frame against fixed map points (ORB-SLAM2's
// Optimizer::PoseOptimization): a few rounds of Levenberg-Marquardt on T_camera_world with a
// Huber kernel; after each round every observation is re-classified by its chi-square, and the
// outliers sit out the next round. The kernel is dropped for the last round(s) as in ORB-SLAM2.
//
// Hand-written Gauss-Newton/LM on the 6x6 normal equations rather than Ceres: the problem has
// one 6-dof block, so Ceres' per-solve set-up dominates (bench/optimize_bench.cpp measures both).
//
// Lines (YPL-SLAM eq 9) enter the same normal equations: a matched segment adds its two endpoint
// distances to the projected map line (eq 8) under a Huber kernel (eq 10), the point and line
// terms scaled by lambda_p and lambda_l (eqs 11-12, point_line_weights.hpp).
#include <span>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/line_measurement.hpp"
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

// One frame segment matched to a map line.
struct LineObservation {
  PluckerLine line_world;
  LineMeasurement measurement;
  bool is_outlier = false;  // in: start excluded; out: the final classification
};

// The line terms of a pose solve and the weights of eq 9. Without lines and with
// point_weight = 1 the solve is ORB-SLAM2's.
struct PoseLineTerms {
  std::span<LineObservation> lines;
  double point_weight = 1.0;  // lambda_p, multiplies every point measurement's weight
  double line_weight = 1.0;   // lambda_l, multiplies every line measurement's weight
  // Eq 10's delta on a line's error (the norm of its two endpoint distances), pixels.
  double huber_delta_px = 2.0;
  // Two endpoint distances: 2 degrees of freedom, 95 %.
  double chi2_line = kChi2Mono95;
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

// Optimises T_camera_world; the observations' is_outlier flags (points and lines) are read and
// rewritten. inlier_count counts both kinds.
[[nodiscard]] PoseOptimizationResult optimize_pose(const SE3& initial_T_camera_world,
                                                   const PinholeCamera& camera, double bf,
                                                   std::span<PoseObservation> observations,
                                                   const PoseOptimizerSettings& settings = {},
                                                   const PoseLineTerms& lines = {});

}  // namespace stillslam
