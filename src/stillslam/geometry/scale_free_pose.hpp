#pragma once
// The rigid pose a similarity stands for in a monocular map.
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

// The rigid pose [R | t/s] of a similarity S_cw = [sR | t]: it projects every point where S_cw
// does (the scale only moves points along their rays), and it is the pose a keyframe takes after
// a Sim(3) loop correction (ORB-SLAM sec. VI-D). Exact for s = 1.
[[nodiscard]] inline SE3 scale_free_pose(const Sim3& S_cw) {
  SE3 pose = S_cw.rigid();  // copied, not rebuilt: the quaternion is not normalised again
  pose.set_translation(S_cw.translation() / S_cw.scale());
  return pose;
}

}  // namespace stillslam
