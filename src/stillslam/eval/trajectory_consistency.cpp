#include "stillslam/eval/trajectory_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "stillslam/eval/error_statistics.hpp"
#include "stillslam/eval/timestamp_index.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

double median_or_zero(std::span<const double> values) {
  return values.empty() ? 0.0 : median_of(values);
}

// The pose nearest in time to `timestamp` (trajectory sorted by time), if within max_difference.
std::optional<SE3> pose_at(const Trajectory& trajectory, double timestamp, double max_difference) {
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), timestamp,
                       [](const StampedPose& pose, double t) { return pose.timestamp < t; });
  const StampedPose* best = nullptr;
  if (after != trajectory.end()) {
    best = &*after;
  }
  if (after != trajectory.begin()) {
    const StampedPose& before = *std::prev(after);
    if (best == nullptr ||
        std::abs(before.timestamp - timestamp) <= std::abs(best->timestamp - timestamp)) {
      best = &before;
    }
  }
  if (best == nullptr || std::abs(best->timestamp - timestamp) > max_difference) {
    return std::nullopt;
  }
  return best->pose;
}

}  // namespace

std::vector<double> reprojection_errors(std::span<const LiftedMatch> matches,
                                        const SE3& second_from_first, const PinholeCamera& camera) {
  std::vector<double> errors;
  errors.reserve(matches.size());
  for (const LiftedMatch& match : matches) {
    const Eigen::Vector3d point_second = second_from_first * match.point_first;
    if (point_second.z() <= 0.0) {
      continue;
    }
    errors.push_back((camera.project(point_second) - match.pixel_second).norm());
  }
  return errors;
}

ConsistencyResult trajectory_consistency(std::span<const FramePairMatches> pairs,
                                         const Trajectory& trajectory, const PinholeCamera& camera,
                                         const ConsistencyOptions& options) {
  ConsistencyResult result;
  const Trajectory by_time = index_by_timestamp(trajectory);
  const SE3 colour_from_body = options.body_from_colour.inverse();
  std::vector<double> all_errors;
  for (const FramePairMatches& pair : pairs) {
    const auto world_from_first = pose_at(by_time, pair.first_timestamp, options.max_difference);
    const auto world_from_second = pose_at(by_time, pair.second_timestamp, options.max_difference);
    if (!world_from_first || !world_from_second) {
      continue;
    }
    // T_c2_c1 = T_c_b T_b2_w T_w_b1 T_b_c
    const SE3 second_from_first = colour_from_body * world_from_second->inverse() *
                                  *world_from_first * options.body_from_colour;
    const std::vector<double> errors = reprojection_errors(pair.matches, second_from_first, camera);
    result.pairs.push_back(
        {pair.first_timestamp, pair.second_timestamp, errors.size(), median_or_zero(errors)});
    all_errors.insert(all_errors.end(), errors.begin(), errors.end());
  }
  if (result.pairs.empty()) {
    throw Error("the trajectory has no poses at the frame pairs' timestamps (within " +
                std::to_string(options.max_difference) + " s)");
  }
  result.matches = all_errors.size();
  if (!all_errors.empty()) {
    const auto within = [&all_errors](double limit) {
      const auto count = std::count_if(all_errors.begin(), all_errors.end(),
                                       [limit](double e) { return e < limit; });
      return static_cast<double>(count) / static_cast<double>(all_errors.size());
    };
    result.within_2px = within(2.0);
    result.within_3px = within(3.0);
    result.median_px = median_or_zero(all_errors);
  }
  return result;
}

}  // namespace stillslam
