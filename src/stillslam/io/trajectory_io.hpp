#pragma once
// Trajectory files: TUM RGB-D format ("timestamp tx ty tz qx qy qz qw", camera-to-world) for
// reading and writing, KITTI odometry format (3x4 row-major per line) for writing.
#include <filesystem>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

// Reads a TUM trajectory. Lines whose first non-blank character is '#' and blank lines are
// skipped; spaces, tabs and commas all separate values, as in TUM's associate.py. Poses are
// returned in file order (duplicates and unsorted stamps included): evaluation applies the
// TUM tools' own "dictionary keyed by timestamp" semantics (see eval/timestamp_index.hpp).
// The quaternion is normalised. Throws stillslam::Error naming the file and line for an
// unreadable file, a line without exactly 8 numbers, a non-finite value or a zero quaternion.
Trajectory read_tum_trajectory(const std::filesystem::path& file);

// Writes TUM format atomically: timestamps with 6 decimals (as the TUM tools print them),
// every other value with the shortest representation that reads back bit-identically.
void write_tum_trajectory(const std::filesystem::path& file, const Trajectory& trajectory);

// Writes KITTI format atomically: the 12 values of the 3x4 matrix [R | t] row-major per line,
// each with the shortest representation that reads back bit-identically. KITTI has no
// timestamps; lines follow the order of `trajectory`.
void write_kitti_trajectory(const std::filesystem::path& file, const Trajectory& trajectory);

}  // namespace stillslam
