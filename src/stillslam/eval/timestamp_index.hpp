#pragma once
// The TUM benchmark tools load a trajectory into a Python dict keyed by timestamp and then walk
// its sorted keys. This reproduces that view: sorted by timestamp, and for a timestamp that
// occurs more than once the pose of its LAST occurrence in the file wins (dict assignment).
#include <vector>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

Trajectory index_by_timestamp(const Trajectory& trajectory);

// The stamps of `trajectory`, in its order.
std::vector<double> timestamps_of(const Trajectory& trajectory);

}  // namespace stillslam
