#pragma once
// Two-view reconstruction for monocular map initialisation (ORB-SLAM, Mur-Artal, Montiel, Tardos
// 2015, sec. IV): a homography (planar or low-parallax scene) and a fundamental matrix (general
// scene) computed in parallel RANSACs over the same minimal samples, the model chosen by
// R_H = S_H / (S_H + S_F) (eq. 2), the relative motion recovered from it (the eight solutions of
// Faugeras' homography decomposition, or the four of E = K^T F K) and the one accepted whose
// triangulated points pass the checks: in front of both cameras, reprojection within the gate,
// enough parallax, enough points, and no second hypothesis nearly as good.
#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/solve/ransac_sampling.hpp"

namespace stillslam::solve {

// ORB-SLAM2's Initializer defaults (sigma 1 px, 200 iterations).
struct TwoViewSettings {
  int ransac_iterations = 200;
  std::uint32_t seed = kDefaultRansacSeed;
  double sigma_px = 1.0;
  double homography_ratio = 0.45;  // eq. 2: R_H above this reconstructs from the homography
  double min_parallax_deg = 1.0;   // the winner's (50th smallest) parallax must reach this
  int min_triangulated = 50;       // points triangulated with parallax
  // The winner must explain this share of its model's inliers (ORB-SLAM's 0.9 N).
  double min_good_fraction = 0.9;
  // Fundamental: no other hypothesis may reach this share of the winner's good points.
  double fundamental_similar_fraction = 0.7;
  // Homography: the second best hypothesis must stay under this share of the best.
  double homography_second_best_fraction = 0.75;
  double reprojection_chi2 = 4.0;  // squared reprojection error / sigma^2 a point must stay under
};

// A relative motion x_2 = R x_1 + t (camera 2 from camera 1), |t| = 1.
struct MotionHypothesis {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// Faugeras' SVD decomposition of the calibrated homography K^-1 H_21 K (Faugeras & Lustman 1988,
// as ORB-SLAM2's ReconstructH): eight hypotheses, or none when two singular values coincide (the
// decomposition is not unique: a pure rotation, say).
std::vector<MotionHypothesis> decompose_homography(const Eigen::Matrix3d& H21,
                                                   const Eigen::Matrix3d& K);

// The four (R, t) of an essential matrix (Hartley & Zisserman result 9.19): R in {U W V^T,
// U W^T V^T} (made proper rotations), t = +-u_3.
std::array<MotionHypothesis, 4> decompose_essential(const Eigen::Matrix3d& E21);

// What triangulating the pairs with one hypothesis gives (ORB-SLAM2's CheckRT).
struct HypothesisCheck {
  int good = 0;  // pairs in front of both cameras (unless nearly parallel) and reprojecting
  double parallax_deg = 0.0;  // the 50th smallest parallax of the good pairs (all, if fewer)
  // Per pair, the point in camera 1's frame, set for good pairs with parallax (cos < 0.99998).
  std::vector<std::optional<Eigen::Vector3d>> points;
};

HypothesisCheck check_motion(const MotionHypothesis& motion,
                             std::span<const Eigen::Vector2d> pixels1,
                             std::span<const Eigen::Vector2d> pixels2, const std::vector<bool>& use,
                             const PinholeCamera& camera, const TwoViewSettings& settings);

enum class TwoViewModel { homography, fundamental };

enum class TwoViewFailure {
  none,
  too_few_pairs,       // fewer than the 8 a fundamental sample needs
  no_model,            // every sample degenerate
  decomposition,       // the homography's singular values coincide
  too_few_points,      // the best hypothesis triangulates too few pairs
  ambiguous,           // a second hypothesis explains nearly as many
  too_little_parallax  // the best hypothesis' points are too close to parallel rays
};

std::string_view failure_name(TwoViewFailure failure);

struct TwoViewReconstruction {
  TwoViewFailure failure = TwoViewFailure::too_few_pairs;
  TwoViewModel model = TwoViewModel::fundamental;
  double homography_score = 0.0;   // S_H
  double fundamental_score = 0.0;  // S_F
  double homography_ratio = 0.0;   // R_H
  int model_inliers = 0;
  SE3 T_second_first;                                  // camera 2 from camera 1, |t| = 1
  std::vector<std::optional<Eigen::Vector3d>> points;  // per pair, camera 1's frame
  int triangulated = 0;
  double parallax_deg = 0.0;

  [[nodiscard]] bool success() const { return failure == TwoViewFailure::none; }
};

// pixels1[i] <-> pixels2[i] are undistorted pixels of one camera in two views.
TwoViewReconstruction reconstruct_two_view(std::span<const Eigen::Vector2d> pixels1,
                                           std::span<const Eigen::Vector2d> pixels2,
                                           const PinholeCamera& camera,
                                           const TwoViewSettings& settings = {});

}  // namespace stillslam::solve
