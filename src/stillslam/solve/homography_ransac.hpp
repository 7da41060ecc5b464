#pragma once
// Homography between two views from matched undistorted pixels: Hartley-normalised DLT (Hartley &
// Zisserman alg. 4.2) scored by the symmetric transfer error as ORB-SLAM's initialiser does
// (Mur-Artal et al. 2015, sec. IV-A, eq. 1: chi-square truncated at the 2-dof 95 % gate 5.99,
// in both images).
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace stillslam::solve {

struct HomographyScoring {
  double sigma_px = 1.0;
  // chi-square, 2 degrees of freedom, 95 %: a squared transfer error / sigma^2 above is an
  // outlier; an inlier adds (5.991 - chi2) to the score, in each image.
  double inlier_chi2 = 5.991;
  double score_chi2 = 5.991;
};

// x2 ~ H x1 from >= 4 pairs (least squares for more); nullopt for fewer pairs or a degenerate
// system (three collinear points of a four-point sample: a second null direction).
std::optional<Eigen::Matrix3d> homography_dlt(std::span<const Eigen::Vector2d> pixels1,
                                              std::span<const Eigen::Vector2d> pixels2,
                                              double degeneracy_ratio = 1e-9);

struct HomographyScore {
  double value = 0.0;  // S_H: the sum over both images of (score_chi2 - chi2) of the inliers
  int inlier_count = 0;
};

// ORB-SLAM's CheckHomography: transfer x1 by H into the second image and x2 by H^-1 into the
// first; a pair is an inlier when both transfers pass the gate. Fills `inliers` when given.
HomographyScore score_homography(const Eigen::Matrix3d& H, std::span<const Eigen::Vector2d> pixels1,
                                 std::span<const Eigen::Vector2d> pixels2,
                                 const HomographyScoring& scoring, std::vector<bool>* inliers);

}  // namespace stillslam::solve
