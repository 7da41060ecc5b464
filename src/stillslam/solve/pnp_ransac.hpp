#pragma once
// Absolute camera pose from 2D-3D correspondences, for relocalisation (ORB-SLAM's PnPsolver):
// seeded RANSAC over minimal 4-point AP3P solutions (Ke & Roumeliotis 2017, OpenCV's
// SOLVEPNP_AP3P, the fourth point picks among the up to four P3P roots), inliers gated by a
// chi-square test scaled by each keypoint's octave sigma^2, then Gauss-Newton refinement of the
// sigma-weighted reprojection error over all inliers.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

struct PnpCorrespondence {
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // undistorted
  double sigma2 = 1.0;  // pixel variance at the keypoint's octave (scale_factor^(2 octave))
};

struct PnpSettings {
  RansacSettings ransac{
      .probability = 0.99, .min_inliers = 10, .max_iterations = 300, .seed = kDefaultRansacSeed};
  // chi-square, 2 degrees of freedom, 95 %: squared reprojection error below 5.991 sigma^2.
  double inlier_chi2 = 5.991;
  // Gauss-Newton refinement: rounds of (refine on inliers, re-gate inliers), iterations per round.
  int refinement_rounds = 2;
  int gauss_newton_iterations = 10;
  // Inlier points must span more than a line: the second singular value of their centred
  // coordinates over the first, below which the pose about that line is undetermined.
  double min_spread_ratio = 1e-6;
};

struct PnpResult {
  SE3 T_camera_world;
  std::vector<bool> inliers;  // one per correspondence
  int inlier_count = 0;
  int iterations = 0;
  double rms_reprojection_px = 0.0;  // over the final inliers, unweighted
  bool valid = false;

  explicit operator bool() const { return valid; }
};

// Invalid result (valid = false) for fewer than max(4, min_inliers) correspondences, collinear
// or coincident points, or no hypothesis reaching min_inliers.
PnpResult estimate_pose_pnp_ransac(std::span<const PnpCorrespondence> correspondences,
                                   const PinholeCamera& camera, const PnpSettings& settings = {});

// Gauss-Newton on sum_i |pixel_i - project(T p_i)|^2 / sigma2_i over the given subset, starting
// from `initial`; returns the refined pose, or nullopt when the normal equations are singular.
std::optional<SE3> refine_pose_gauss_newton(std::span<const PnpCorrespondence> correspondences,
                                            const std::vector<bool>& use,
                                            const PinholeCamera& camera, const SE3& initial,
                                            int iterations);

}  // namespace stillslam::solve
