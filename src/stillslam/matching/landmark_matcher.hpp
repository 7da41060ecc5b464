#pragma once
// Matching between landmarks and keypoints, the searches of ORB-SLAM's tracking and mapping:
// by projection (from the last frame, from the local map, into a keyframe for fusion, under a
// loop transform), by bag-of-words node (reference keyframe, relocalisation), and between two
// keyframes for triangulation. Geometry predicts where to look; descriptors decide.
#include <cstddef>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/map/frame.hpp"
#include "stillslam/map/keyframe.hpp"
#include "stillslam/map/map_point.hpp"

namespace stillslam {

// Where a landmark falls in a frame, if it can be seen there (ORB-SLAM's isInFrustum).
struct LandmarkProjection {
  MapPoint* point = nullptr;
  Eigen::Vector2d pixel;
  double u_right = -1.0;
  double distance = 0.0;
  double view_cosine = 1.0;
  int predicted_octave = 0;
};

// Whether an undistorted pixel lies within a frame's image bounds (the frustum test of every
// projection search, points and lines).
[[nodiscard]] bool in_image(const ImageBounds& bounds, const Eigen::Vector2d& pixel);

// For project_landmark: no limit on the viewing angle.
inline constexpr double kAnyViewAngle = -2.0;

// Projects `point` with `pose_cw`; nullopt when behind the camera, outside the image, outside
// the point's scale-invariance distance range or seen at more than 60 degrees from its normal
// (min_view_cosine). `features` gives the pyramid and the undistorted image bounds of the
// target frame. Every projection search of points goes through it.
std::optional<LandmarkProjection> project_landmark(MapPoint* point, const SE3& pose_cw,
                                                   const CameraRig& rig,
                                                   const OrbFeatures& features,
                                                   double min_view_cosine = 0.5);

class LandmarkMatcher {
 public:
  explicit LandmarkMatcher(OrbMatcherSettings settings = {}) : settings_(settings) {}

  // Landmarks of `last` (inliers only) projected into `current` with its predicted pose;
  // radius = radius_factor x scale of the octave. Returns the number of new matches.
  int match_last_frame(Frame& current, const Frame& last, float radius_factor) const;

  // Local-map landmarks visible in `current` (precomputed projections) matched into features
  // that have no landmark yet. radius_factor grows the search after a relocalisation.
  int match_local_landmarks(Frame& current, const std::vector<LandmarkProjection>& visible,
                            float radius_factor) const;

  // Keyframe landmarks matched to frame features sharing a vocabulary node (both need
  // feature vectors). Writes into frame.landmarks; returns the number of matches.
  int match_by_bow(const KeyFrame& keyframe, Frame& frame) const;

  // Landmarks of kf2 matched to keypoints of kf1 by vocabulary node (ORB-SLAM2's SearchByBoW
  // between keyframes, for loop verification): result[i] is kf2's landmark matched to kf1's
  // keypoint i, or nullptr. Only keypoints of kf1 that have a landmark are matched.
  std::vector<MapPoint*> match_keyframes_by_bow(const KeyFrame& kf1, const KeyFrame& kf2) const;

  // For relocalisation's second pass: landmarks of `keyframe` not in `already_found`,
  // projected with the frame's current pose estimate.
  int match_keyframe_by_projection(Frame& frame, const KeyFrame& keyframe,
                                   const std::set<MapPoint*>& already_found, float radius,
                                   int max_distance) const;

  // Unmatched feature pairs between two keyframes that share a vocabulary node and satisfy the
  // epipolar constraint x2^T F_21 x1 = 0 (x1 in kf1, x2 in kf2, undistorted pixels), for
  // triangulating new landmarks. Pairs (index in kf1, index in kf2).
  std::vector<std::pair<std::size_t, std::size_t>> match_for_triangulation(
      const KeyFrame& kf1, const KeyFrame& kf2, const Eigen::Matrix3d& fundamental_21) const;

  // Projects `points` into `keyframe` and merges each with the landmark already there (the one
  // seen by more keyframes wins) or adds the observation. Returns the number fused.
  int fuse(KeyFrame& keyframe, const std::vector<MapPoint*>& points, float radius_factor) const;

  // Loop closing: landmarks projected into `keyframe` with an arbitrary pose (the loop
  // transform), filling `matches[i]` for keypoints without a match yet.
  int match_with_pose(const KeyFrame& keyframe, const SE3& pose_cw,
                      const std::vector<MapPoint*>& points, std::vector<MapPoint*>& matches,
                      float radius) const;

  [[nodiscard]] const OrbMatcherSettings& settings() const { return settings_; }

 private:
  OrbMatcherSettings settings_;
};

}  // namespace stillslam
