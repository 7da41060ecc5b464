#include "stillslam/eval/timestamp_index.hpp"

#include <algorithm>
#include <cstddef>

namespace stillslam {

Trajectory index_by_timestamp(const Trajectory& trajectory) {
  Trajectory sorted = trajectory;
  // A stable sort keeps file order among equal stamps, so the last of a run is the file's last.
  std::stable_sort(sorted.begin(), sorted.end(), [](const StampedPose& a, const StampedPose& b) {
    return a.timestamp < b.timestamp;
  });
  Trajectory unique;
  unique.reserve(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const bool last_of_its_stamp =
        i + 1 == sorted.size() || sorted[i + 1].timestamp != sorted[i].timestamp;
    if (last_of_its_stamp) {
      unique.push_back(sorted[i]);
    }
  }
  return unique;
}

std::vector<double> timestamps_of(const Trajectory& trajectory) {
  std::vector<double> stamps;
  stamps.reserve(trajectory.size());
  for (const auto& pose : trajectory) {
    stamps.push_back(pose.timestamp);
  }
  return stamps;
}

}  // namespace stillslam
