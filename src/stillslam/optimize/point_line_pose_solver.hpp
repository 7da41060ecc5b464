#pragma once
// Pose-only optimisation from points and lines together (YPL-SLAM eq 9): point reprojection
// errors and line endpoint distances (eq 8), each under a Huber kernel (eq 10), weighted by
// lambda_p and lambda_l (eqs 11-12). As ORB-SLAM2's pose optimisation it runs rounds: after
// each, every observation is classified by its chi-square and the outliers sit out the next
// round.
//
// The solve is pose_optimizer's hand-written Levenberg-Marquardt with the line terms in the same
// 6x6 normal equations, 3x faster than a Ceres problem per round for one 6-dof block
// (bench/optimize_bench.cpp, BM_PointLinePose*). It runs the rounds the Ceres solve ran and
// reaches the minimum of each: on 1994 solves of real Bonn and 7-Scenes frames its pose was
// within 5e-9 m of the Ceres scheme run to convergence, with the same inliers, where Ceres with
// its default 1e-6 function tolerance had stopped up to 3.7 mm short (README, issue 14). This
// adapter turns eq 12's weights into the solve's terms and reports the inliers of each kind.
#include <span>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_settings.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/point_line_weights.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"

namespace stillslam {

// The rounds of the point-line solve: as many as `points` runs, but each continuing from the
// last round's pose, with eq 10's kernels in every round and no early stop (the scheme the
// Ceres solve had: tests/optimize/ceres_point_line_scheme.hpp).
[[nodiscard]] inline PoseOptimizerSettings point_line_rounds(PoseOptimizerSettings points) {
  points.restart_each_round = false;
  points.robust_rounds = points.rounds;
  points.min_inliers = 0;
  return points;
}

struct PointLinePoseSettings {
  PoseOptimizerSettings pose = point_line_rounds({});  // rounds, iterations, point gates
  // Two endpoint distances: 2 degrees of freedom, 95 %.
  double chi2_line = kChi2Mono95;
  double line_huber_delta_px = PointLineWeightSettings{}.huber_delta_px;
};

struct PointLinePoseResult {
  SE3 T_camera_world;
  int point_inliers = 0;
  int line_inliers = 0;
  int rounds_run = 0;
};

// The observations' is_outlier flags are read and rewritten. Point measurements keep their own
// weight, multiplied by weights.point; line measurements theirs, multiplied by weights.line.
[[nodiscard]] PointLinePoseResult optimize_pose_points_lines(
    const SE3& initial_T_camera_world, const PinholeCamera& camera, double bf,
    std::span<PoseObservation> points, std::span<LineObservation> lines,
    const PointLineWeights& weights, const PointLinePoseSettings& settings = {});

}  // namespace stillslam
