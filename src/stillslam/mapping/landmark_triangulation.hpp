#pragma once
// New landmarks from matches between the new keyframe and its covisible neighbours (ORB-SLAM2's
// CreateNewMapPoints): two-view triangulation where the rays' parallax is better than what the
// depth sensor gives, otherwise the keypoint's own depth (RGB-D, stereo); monocular keypoints are
// triangulated only with neighbours whose baseline is at least 1 % of their median scene depth
// and rays more than ~1.15 degrees apart. Every candidate must reproject within chi-square
// bounds in both keyframes and have a consistent scale.
#include <vector>

#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {

// F_21 with x2^T F_21 x1 = 0 for undistorted pixels of kf1 (x1) and kf2 (x2).
Eigen::Matrix3d fundamental_between(const KeyFrame& kf1, const KeyFrame& kf2);

// Creates the landmarks; returns them (the caller watches them as recent landmarks).
// The caller holds the map's write lock.
std::vector<MapPoint*> triangulate_new_landmarks(Map& map, KeyFrame& keyframe,
                                                 const LandmarkMatcher& matcher,
                                                 const MappingSettings& settings);

}  // namespace stillslam
