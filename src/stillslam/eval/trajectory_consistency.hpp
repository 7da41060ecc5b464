#pragma once
// How well a trajectory agrees with the sequence's own images. For frame pairs some frames
// apart, keypoints of the first frame are lifted to 3-D with their depth, moved by the
// trajectory's relative motion and projected into the second frame, next to the keypoint their
// descriptor matched there. A trajectory that moves the camera as the images say puts them on
// their matches (to within the keypoint noise); one that does not misses by more, and by more
// the longer the gap. ATE only compares an estimate with a ground truth; this scores either of
// them, the ground truth included, against the data (and a calibration along with it).
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

// A keypoint of the first frame lifted to 3-D (first colour camera's frame, metres) and the
// undistorted pixel of its match in the second frame.
struct LiftedMatch {
  Eigen::Vector3d point_first = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_second = Eigen::Vector2d::Zero();
};

struct FramePairMatches {
  double first_timestamp = 0.0;
  double second_timestamp = 0.0;
  std::vector<LiftedMatch> matches;
};

// Reprojection error (pixels) of each match whose point lies in front of the second camera
// under T_second_first; the others are left out.
std::vector<double> reprojection_errors(std::span<const LiftedMatch> matches,
                                        const SE3& second_from_first, const PinholeCamera& camera);

struct ConsistencyOptions {
  // A pair counts when the trajectory has a pose within this of each of its stamps (s).
  double max_difference = 0.02;
  // Where the trajectory's body sits relative to the colour camera: identity for a colour-camera
  // trajectory; the depth camera's pose (depth_from_colour) for a ground truth that tracked the
  // depth camera, as 7-Scenes' KinectFusion poses do.
  SE3 body_from_colour;
};

struct PairConsistency {
  double first_timestamp = 0.0;
  double second_timestamp = 0.0;
  std::size_t matches = 0;
  double median_px = 0.0;
};

struct ConsistencyResult {
  std::vector<PairConsistency> pairs;  // the pairs the trajectory covers, in input order
  std::size_t matches = 0;             // over those pairs
  double median_px = 0.0;
  double within_2px = 0.0;  // fraction of the matches
  double within_3px = 0.0;
};

// Scores `trajectory` (T_world_body, in any order) on `pairs`. Throws stillslam::Error
// when it covers none of them.
ConsistencyResult trajectory_consistency(std::span<const FramePairMatches> pairs,
                                         const Trajectory& trajectory, const PinholeCamera& camera,
                                         const ConsistencyOptions& options = {});

}  // namespace stillslam
