#pragma once
// Duplicate landmarks are merged between the new keyframe and its neighbours of first and
// second order (ORB-SLAM2's SearchInNeighbors), then the keyframe's graph edges are refreshed.
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {

// Returns the number of fusions. The caller holds the map's write lock.
int fuse_with_neighbours(KeyFrame& keyframe, const LandmarkMatcher& matcher,
                         const MappingSettings& settings);

}  // namespace stillslam
