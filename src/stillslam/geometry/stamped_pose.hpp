#pragma once
// A trajectory is a time-ordered list of camera-to-world poses (T_world_camera).
#include <vector>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct StampedPose {
  double timestamp = 0.0;  // seconds
  SE3 pose;                // T_world_camera
};

using Trajectory = std::vector<StampedPose>;

}  // namespace stillslam
