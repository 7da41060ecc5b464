#include "stillslam/dynamics/camera_motion_history.hpp"

#include <algorithm>

namespace stillslam {

void CameraMotionHistory::record(double timestamp, const std::optional<SE3>& pose_cw) {
  poses_.emplace_back(timestamp, pose_cw);
  while (poses_.size() > capacity_) {
    poses_.pop_front();
  }
}

std::optional<SE3> CameraMotionHistory::pose_at(double timestamp) const {
  // Timestamps are the frames' own, passed through unchanged: equal means the same frame.
  const auto found = std::find_if(poses_.rbegin(), poses_.rend(),
                                  [&](const auto& entry) { return entry.first == timestamp; });
  return found == poses_.rend() ? std::nullopt : found->second;
}

std::optional<SE3> CameraMotionHistory::motion_between(double earlier, double later) const {
  const std::optional<SE3> from = pose_at(earlier);
  const std::optional<SE3> to = pose_at(later);
  if (!from || !to) {
    return std::nullopt;
  }
  return *to * from->inverse();
}

}  // namespace stillslam
