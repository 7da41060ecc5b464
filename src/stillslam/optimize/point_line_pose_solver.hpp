#pragma once
// Pose-only optimisation from points and lines together (YPL-SLAM eq 9): point reprojection
// errors and line endpoint distances (eq 8), each under a Huber kernel (eq 10), weighted by
// lambda_p and lambda_l (eqs 11-12), solved with Ceres on SE(3). As ORB-SLAM2's pose
// optimisation it runs rounds: after each, every observation is classified by its chi-square
// and the outliers sit out the next round.
//
// Ceres rather than pose_optimizer.cpp's hand-written LM: this is the reference that the later
// slice wiring lines into tracking can time against; the residuals are the ones local BA will
// share.
#include <span>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_settings.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/point_line_weights.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"

namespace stillslam {

// One frame segment matched to a map line.
struct LineObservation {
  PluckerLine line_world;
  LineMeasurement measurement;
  bool is_outlier = false;  // in: start excluded; out: the final classification
};

struct PointLinePoseSettings {
  int rounds = 4;
  int iterations_per_round = 10;
  double chi2_mono = kChi2Mono95;
  double chi2_stereo = kChi2Stereo95;
  // Two endpoint distances: 2 degrees of freedom, 95 %.
  double chi2_line = kChi2Mono95;
  double line_huber_delta_px = PointLineWeightSettings{}.huber_delta_px;
  int min_observations = 3;  // points plus lines; fewer: the pose is left as it is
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

// Chi-square of a line observation at a pose: inv_sigma2 |e|^2 with e of eq 8.
[[nodiscard]] double line_chi2(const PinholeCamera& camera, const SE3& T_camera_world,
                               const LineObservation& observation);

}  // namespace stillslam
