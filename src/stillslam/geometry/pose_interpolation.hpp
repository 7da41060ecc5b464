#pragma once
// A trajectory's pose at any time inside it: translation interpolated linearly and rotation by
// slerp between the two poses around that time.
#include <optional>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

// nullopt before the first or after the last pose (no extrapolation). `trajectory` must be
// time-ordered.
[[nodiscard]] std::optional<SE3> pose_at(const Trajectory& trajectory, double timestamp);

}  // namespace stillslam
