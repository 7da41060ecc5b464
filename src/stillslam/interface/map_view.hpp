#pragma once
// A copy of the map's geometry for drawing it (the viewer, map.json / map.ply): landmark
// positions, keyframe poses and the covisibility graph. It owns plain values, so it can cross
// threads and outlive the tracker; trackers with a map fill it under their map's lock.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

struct MapViewKeyframe {
  std::uint64_t id = 0;
  double timestamp = 0.0;
  SE3 pose;  // T_world_camera
};

// Two keyframes sharing `weight` landmarks (an edge of the covisibility graph), by keyframe id.
struct CovisibilityEdge {
  std::uint64_t first = 0;
  std::uint64_t second = 0;
  int weight = 0;
};

struct MapView {
  std::vector<Eigen::Vector3f> landmarks;      // active point landmarks, world frame, by id
  std::vector<MapViewKeyframe> keyframes;      // active keyframes, by id
  std::vector<CovisibilityEdge> covisibility;  // each edge once (first < second)
};

}  // namespace stillslam
