#pragma once
// The camera poses of the recently tracked frames, by timestamp: how far the camera has moved
// since the frame an older detection came from.
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

class CameraMotionHistory {
 public:
  // Keeps the poses of the last `capacity` frames (a carried detection older than that has
  // expired long before).
  explicit CameraMotionHistory(std::size_t capacity = 64) : capacity_(capacity) {}

  // After tracking a frame: its T_camera_world, or nullopt when it was lost.
  void record(double timestamp, const std::optional<SE3>& pose_cw);

  // T_camera_world of the frame at `timestamp`, when it was tracked and is still kept.
  [[nodiscard]] std::optional<SE3> pose_at(double timestamp) const;

  // T_later_earlier between two recorded frames, when both were tracked.
  [[nodiscard]] std::optional<SE3> motion_between(double earlier, double later) const;

 private:
  std::size_t capacity_;
  std::deque<std::pair<double, std::optional<SE3>>> poses_;  // oldest first
};

}  // namespace stillslam
