#include "stillslam/geometry/pose_interpolation.hpp"

#include <algorithm>

namespace stillslam {

std::optional<SE3> pose_at(const Trajectory& trajectory, double timestamp) {
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), timestamp,
                       [](const StampedPose& pose, double t) { return pose.timestamp < t; });
  if (after == trajectory.end()) {
    return std::nullopt;
  }
  if (after->timestamp == timestamp) {
    return after->pose;
  }
  if (after == trajectory.begin()) {
    return std::nullopt;
  }
  const auto before = std::prev(after);
  const double share = (timestamp - before->timestamp) / (after->timestamp - before->timestamp);
  return SE3(before->pose.rotation().slerp(share, after->pose.rotation()),
             (1.0 - share) * before->pose.translation() + share * after->pose.translation());
}

}  // namespace stillslam
