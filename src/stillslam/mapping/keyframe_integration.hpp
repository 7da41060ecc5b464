#pragma once
// First step of local mapping (ORB-SLAM2's ProcessNewKeyFrame): the landmarks tracking matched
// learn that the new keyframe sees them, and the keyframe joins the covisibility graph.
#include <vector>

#include "stillslam/map/keyframe.hpp"

namespace stillslam {

// Returns the landmarks the keyframe itself created (to watch as recent landmarks).
// The caller holds the map's write lock.
std::vector<MapPoint*> integrate_keyframe(KeyFrame& keyframe);

}  // namespace stillslam
