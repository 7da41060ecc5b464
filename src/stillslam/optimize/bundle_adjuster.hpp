#pragma once
// Local and global bundle adjustment of keyframe poses and map points (ORB-SLAM2's
// Optimizer::LocalBundleAdjustment / GlobalBundleAdjustemnt) on Ceres with a Schur-complement
// solver: points are eliminated first, so the reduced system is over the keyframe poses only.
//
// Two passes as ORB-SLAM2: a short robust pass (Huber), then the observations whose chi-square
// exceeds the 95 % threshold or whose point lies behind the camera are dropped and the rest is
// optimised again without the kernel. Afterwards every observation is tested once more; those
// failing are returned for the caller to erase from the map.
//
// Two landmark kinds share the solve: points (3 parameters) and lines (YPL-SLAM section 3.5:
// the Plücker vector on the orthonormal 4-dof manifold, line_manifold.hpp), observed as the
// endpoint distances of eq 8 under a Huber kernel (eq 10), each term weighted by its
// measurement's lambda (eqs 9, 11-12). Both kinds are eliminated in the Schur complement and
// pass the same outlier test, each with its own chi-square threshold.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_settings.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/line_measurement.hpp"
#include "stillslam/optimize/reprojection.hpp"

namespace stillslam {

struct BundleKeyframe {
  std::uint64_t id = 0;
  SE3 T_camera_world;
  bool fixed = false;  // e.g. keyframes that see local points but are not local themselves
};

struct BundlePoint {
  std::uint64_t id = 0;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  bool fixed = false;
};

struct BundleObservation {
  std::size_t keyframe_index = 0;  // into BundleProblem::keyframes
  std::size_t point_index = 0;     // into BundleProblem::points
  KeypointMeasurement measurement;
};

struct BundleLine {
  std::uint64_t id = 0;
  PluckerLine line_world;
  bool fixed = false;
};

// A segment's endpoints measuring a line; measurement.weight carries lambda_l.
struct BundleLineObservation {
  std::size_t keyframe_index = 0;  // into BundleProblem::keyframes
  std::size_t line_index = 0;      // into BundleProblem::lines
  LineMeasurement measurement;
};

struct BundleProblem {
  PinholeCamera camera;
  double bf = 0.0;  // Camera.bf; needed when any observation is stereo-like
  std::vector<BundleKeyframe> keyframes;
  std::vector<BundlePoint> points;
  std::vector<BundleObservation> observations;
  std::vector<BundleLine> lines;
  std::vector<BundleLineObservation> line_observations;
};

enum class BundleLinearSolver {
  automatic,  // dense Schur up to dense_schur_max_keyframes free keyframes, sparse beyond
  dense_schur,
  sparse_schur,
};

struct BundleAdjustmentOptions {
  int first_pass_iterations = 5;    // ORB-SLAM2: optimize(5) ...
  int second_pass_iterations = 10;  // ... then optimize(10) without the outliers
  double chi2_mono = kChi2Mono95;
  double chi2_stereo = kChi2Stereo95;
  // A line observation's two endpoint distances: 2 degrees of freedom, 95 % (as the pose solve).
  double chi2_line = kChi2Mono95;
  double line_huber_delta_px = PointLineWeightSettings{}.huber_delta_px;  // eq 10, Lines.huberDelta
  bool robust_second_pass = false;  // ORB-SLAM2 removes the kernel for the second pass
  bool second_pass = true;          // false: one robust pass, then the outlier test (global BA)
  BundleLinearSolver linear_solver = BundleLinearSolver::automatic;
  int dense_schur_max_keyframes = 40;
  int num_threads = 1;  // 1 keeps results bit-for-bit reproducible
  // Checked between iterations; when it reads true the solve ends (keeping its progress) and the
  // second pass is skipped, as ORB-SLAM2 does when the local mapper is told to abort.
  const std::atomic<bool>* stop_flag = nullptr;
};

struct BundleAdjustmentResult {
  // Indices into BundleProblem::observations that failed the final chi-square / depth test.
  std::vector<std::size_t> outlier_observations;
  // The same for BundleProblem::line_observations.
  std::vector<std::size_t> outlier_line_observations;
  bool aborted = false;       // the stop flag ended a solve
  int iterations = 0;         // Ceres iterations over both passes
  double initial_cost = 0.0;  // Ceres cost (1/2 sum of weighted, robustified chi2), first pass
  double final_cost = 0.0;    // Ceres cost at the end of the last pass run
};

// Optimises the free keyframe poses, points and lines of `problem` in place. Throws
// stillslam::Error on an observation naming a missing keyframe or landmark, a stereo-like
// observation without bf, or a non-positive weight or inv_sigma2.
BundleAdjustmentResult bundle_adjust(BundleProblem& problem,
                                     const BundleAdjustmentOptions& options = {});

// Global BA: every keyframe free except keyframes[0], which fixes the gauge (the fixed flags
// given are overridden).
BundleAdjustmentResult global_bundle_adjust(BundleProblem& problem,
                                            const BundleAdjustmentOptions& options = {});

}  // namespace stillslam
