#pragma once
// Turns a tracked frame into a keyframe of the map and, for RGB-D, gives the keyframe new
// landmarks from its nearest depth measurements (ORB-SLAM2's StereoInitialization and
// CreateNewKeyFrame): the map grows even before local mapping triangulates anything.
#include "stillslam/map/map.hpp"

namespace stillslam {

struct KeyframeInsertion {
  KeyFrame* keyframe = nullptr;
  int new_points = 0;
};

// Every depth keypoint becomes a landmark (map initialisation); the frame must have a pose.
// The caller holds the map's write lock.
KeyframeInsertion insert_initial_keyframe(Map& map, Frame& frame);

// The frame becomes a keyframe; depth keypoints without a landmark become landmarks, nearest
// first, until `close_points` are made and the depth exceeds the close threshold.
// The caller holds the map's write lock.
KeyframeInsertion insert_keyframe(Map& map, Frame& frame, int close_points);

// A landmark observed by `keyframe` at keypoint `index`, from the keypoint's depth.
MapPoint* create_landmark_from_depth(Map& map, KeyFrame& keyframe, std::size_t index);

}  // namespace stillslam
