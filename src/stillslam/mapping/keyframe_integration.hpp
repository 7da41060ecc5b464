#pragma once
// First step of local mapping (ORB-SLAM2's ProcessNewKeyFrame): the landmarks tracking matched
// (points and lines) learn that the new keyframe sees them, and the keyframe joins the
// covisibility graph.
#include <vector>

#include "stillslam/map/keyframe.hpp"

namespace stillslam {

// The landmarks the keyframe itself created (to watch as recent landmarks).
struct CreatedLandmarks {
  std::vector<MapPoint*> points;
  std::vector<MapLine*> lines;
};

// The caller holds the map's write lock.
CreatedLandmarks integrate_keyframe(KeyFrame& keyframe);

}  // namespace stillslam
