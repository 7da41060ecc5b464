#pragma once
// The score of a fundamental matrix over matched pixels, as ORB-SLAM's initialiser compares it
// with a homography's (defined in fundamental_ransac.cpp beside the RANSAC that uses it).
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stillslam/solve/fundamental_ransac.hpp"

namespace stillslam::solve {

struct FundamentalScore {
  double value = 0.0;  // S_F: the sum over both images of (score_chi2 - chi2) of the gated pairs
  int inlier_count = 0;
};

// ORB-SLAM's CheckFundamental (Mur-Artal et al. 2015, sec. IV-A, eq. 1): the squared distance of
// each point to the epipolar line of its partner, in both images, gated at inlier_chi2 and scored
// as (score_chi2 - chi2) so that the score compares with a homography's. Fills `inliers` when
// given.
FundamentalScore score_fundamental(const Eigen::Matrix3d& F,
                                   std::span<const Eigen::Vector2d> pixels1,
                                   std::span<const Eigen::Vector2d> pixels2,
                                   const FundamentalSettings& settings, std::vector<bool>* inliers);

}  // namespace stillslam::solve
