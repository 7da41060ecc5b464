#pragma once
// Rigid or similarity transform between two sets of 3D points seen by two cameras (loop closing):
// seeded RANSAC over 3-point Horn/Umeyama closed forms, with ORB-SLAM's Sim3Solver inlier test:
// a pair is an inlier when each point, mapped into the other camera and projected, lands within
// the chi-square gate (9.210 sigma^2) of the keypoint there, in both images. The winner is refit
// on all inliers with the same closed form.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

// One matched map point as seen from camera a and camera b.
struct PointPairObservation {
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // in camera a's frame
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // in camera b's frame
  Eigen::Vector2d pixel_a = Eigen::Vector2d::Zero();  // undistorted keypoint in image a
  Eigen::Vector2d pixel_b = Eigen::Vector2d::Zero();
  double sigma2_a = 1.0;  // pixel variance at the keypoint's octave in image a
  double sigma2_b = 1.0;
};

struct RigidSettings {
  // ORB-SLAM's loop closing: Sim3Solver::SetRansacParameters(0.99, 20, 300).
  RansacSettings ransac{
      .probability = 0.99, .min_inliers = 20, .max_iterations = 300, .seed = kDefaultRansacSeed};
  bool estimate_scale = false;  // false: SE(3) for RGB-D (scale fixed to 1); true: Sim(3)
  // chi-square, 2 degrees of freedom, 99 %: squared reprojection error below 9.210 sigma^2.
  double inlier_chi2 = 9.210;
  // A sample (or the inlier set) whose points in a span no more than a line fixes no rotation:
  // second singular value of the centred points over the first.
  double min_spread_ratio = 1e-6;
};

struct RigidResult {
  Sim3 S_a_b;  // p_a = S_a_b * p_b; scale exactly 1 unless estimate_scale
  std::vector<bool> inliers;
  int inlier_count = 0;
  int iterations = 0;
  bool valid = false;

  explicit operator bool() const { return valid; }
};

// Sim3Solver::CheckInliers: a pair is an inlier when b's point mapped by S_a_b projects into
// image a, and a's point mapped by S_a_b^-1 into image b, each within chi2 sigma^2 of its
// keypoint. Fills `inliers` (sized like `pairs`) and returns their count.
int gate_inliers(std::span<const PointPairObservation> pairs, const PinholeCamera& camera_a,
                 const PinholeCamera& camera_b, const Sim3& S_a_b, double chi2,
                 std::vector<bool>& inliers);

// Invalid (valid = false) for fewer than max(3, min_inliers) pairs, collinear or coincident
// points, or no hypothesis reaching min_inliers.
RigidResult estimate_transform_ransac(std::span<const PointPairObservation> pairs,
                                      const PinholeCamera& camera_a, const PinholeCamera& camera_b,
                                      const RigidSettings& settings = {});

}  // namespace stillslam::solve
