#pragma once
// Turns a tracked frame into a keyframe of the map and, for RGB-D, gives the keyframe new
// landmarks from its nearest depth measurements (ORB-SLAM2's StereoInitialization and
// CreateNewKeyFrame): the map grows even before local mapping triangulates anything. Segments
// without a line landmark whose depth supports a 3-D line become line landmarks.
#include "stillslam/map/map.hpp"

namespace stillslam {

struct KeyframeInsertion {
  KeyFrame* keyframe = nullptr;
  int new_points = 0;
  int new_lines = 0;
};

// Every depth keypoint becomes a landmark (map initialisation: the keyframe anchors its map);
// the frame must have a pose.
// The caller holds the map's write lock.
KeyframeInsertion insert_initial_keyframe(Map& map, Frame& frame);

// The frame becomes a keyframe; depth keypoints without a landmark become landmarks, nearest
// first, until `close_points` are made and the depth exceeds the close threshold.
// The caller holds the map's write lock.
KeyframeInsertion insert_keyframe(Map& map, Frame& frame, int close_points);

// Every segment of `frame` (already made `keyframe`) that has no line landmark and a 3-D fit
// from depth becomes a line landmark observed by the keyframe; returns how many. The caller
// holds the map's write lock.
int add_lines_from_depth(Map& map, KeyFrame& keyframe, Frame& frame);

// A landmark observed by `keyframe` at keypoint `index`, from the keypoint's depth.
MapPoint* create_landmark_from_depth(Map& map, KeyFrame& keyframe, std::size_t index);

}  // namespace stillslam
