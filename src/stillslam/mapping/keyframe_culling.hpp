#pragma once
// Redundant keyframes are removed (ORB-SLAM2's KeyFrameCulling): a covisible of the new keyframe
// whose landmarks are nearly all seen by three other keyframes at the same or a finer scale adds
// nothing but cost to every later bundle adjustment.
#include <vector>

#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"

namespace stillslam {

// Returns the culled keyframes. The caller holds the map's write lock.
std::vector<KeyFrame*> cull_redundant_keyframes(Map& map, KeyframeDatabase& database,
                                                KeyFrame& keyframe,
                                                const MappingSettings& settings);

}  // namespace stillslam
