#pragma once
// Fundamental matrix from matched undistorted pixels: Hartley-normalised 8-point algorithm inside
// a seeded RANSAC (ORB-SLAM's Initializer::FindFundamental scoring) with least-squares refits of
// each new best model on its inliers; and the
// point-to-epipolar-line distance that the dynamic-point test thresholds.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

struct FundamentalSettings {
  // ORB-SLAM's initializer: 200 iterations of 8-point samples, sigma = 1 px.
  RansacSettings ransac{
      .probability = 0.99, .min_inliers = 15, .max_iterations = 200, .seed = kDefaultRansacSeed};
  double sigma_px = 1.0;
  // chi-square, 1 degree of freedom, 95 %: a point-to-line distance^2 / sigma^2 above is an
  // outlier. ORB-SLAM scores inliers by (5.991 - chi2) so that F and H scores are comparable.
  double inlier_chi2 = 3.841;
  double score_chi2 = 5.991;
  // A sample whose 8-point system has a second null direction (collinear points, a pure rotation,
  // a plane) determines no unique F; s_8 / s_1 of the normalised system below this is degenerate.
  double degeneracy_ratio = 1e-9;
};

struct FundamentalResult {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();  // p2^T F p1 = 0, unit Frobenius norm, rank 2
  std::vector<bool> inliers;                    // one per input pair
  int inlier_count = 0;
  int iterations = 0;
  double score = 0.0;  // ORB-SLAM's truncated chi-square score of the returned F
  bool valid = false;

  explicit operator bool() const { return valid; }
};

// Eq. 11 of Hu, Li, Shen (enhanced YOLOv7 SLAM) and eqs. 1-3 of YPL-SLAM: the distance from p2 to
// the epipolar line l2 = F p1 = (X, Y, Z)^T, d = |p2^T F p1| / sqrt(X^2 + Y^2), in pixels.
// Infinity when F p1 is not a line (X = Y = 0), so such a point never passes as static.
double epipolar_distance(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                         const Eigen::Vector2d& p2);

// Normalised 8-point least-squares F (Hartley 1997) from >= 8 pairs, rank 2 enforced; nullopt
// when fewer than 8 pairs are given or the system is degenerate (see degeneracy_ratio).
std::optional<Eigen::Matrix3d> fundamental_eight_point(std::span<const Eigen::Vector2d> pixels1,
                                                       std::span<const Eigen::Vector2d> pixels2,
                                                       double degeneracy_ratio = 1e-9);

// RANSAC over 8-point samples, scored in both images (distances of p2 to F p1 and of p1 to
// F^T p2); each new best model is refit by least squares on its inliers (LO-RANSAC) and rescored.
// Invalid (valid = false, F zero) for mismatched sizes, fewer than 8 pairs, every sample
// degenerate, or fewer than min_inliers.
FundamentalResult estimate_fundamental_ransac(std::span<const Eigen::Vector2d> pixels1,
                                              std::span<const Eigen::Vector2d> pixels2,
                                              const FundamentalSettings& settings = {});

}  // namespace stillslam::solve
