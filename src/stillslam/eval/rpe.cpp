#include "stillslam/eval/rpe.hpp"

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "stillslam/eval/timestamp_index.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// evaluate_rpe.py's ominus(a, b) = inv(a) * b, on 4x4 homogeneous matrices as the script does.
Eigen::Matrix4d ominus(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  return a.inverse() * b;
}

// The script's compute_angle: arccos of (trace(R) - 1) / 2 clamped to [-1, 1]
// (Ma et al., "An Invitation to 3-D Vision", p. 27).
double rotation_angle(const Eigen::Matrix4d& transform) {
  const double cosine = (transform.topLeftCorner<3, 3>().trace() - 1.0) / 2.0;
  return std::acos(std::min(1.0, std::max(-1.0, cosine)));
}

// The script's check that the two stamp lists overlap at all before pairing.
std::size_t overlapping_estimate_stamps(std::span<const double> gt_stamps,
                                        std::span<const double> est_stamps, double offset) {
  std::set<double> returned;
  for (const double t_est : est_stamps) {
    const double t_gt = gt_stamps[find_closest_index(gt_stamps, t_est + offset)];
    returned.insert(est_stamps[find_closest_index(est_stamps, t_gt - offset)]);
  }
  return returned.size();
}

// Pairs (i, j) of estimate indices that are `delta` apart on the chosen index; like the script,
// a pair whose end is the last estimate is dropped.
std::vector<std::pair<std::size_t, std::size_t>> fixed_delta_pairs(
    std::span<const double> est_stamps, const RpeOptions& options) {
  std::vector<double> index(est_stamps.begin(), est_stamps.end());
  if (options.unit == DeltaUnit::frames) {
    for (std::size_t i = 0; i < index.size(); ++i) {
      index[i] = static_cast<double>(i);
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < index.size(); ++i) {
    const std::size_t j = find_closest_index(index, index[i] + options.delta);
    if (j != index.size() - 1) {
      pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

}  // namespace

DeltaUnit parse_delta_unit(std::string_view name) {
  if (name == "s") {
    return DeltaUnit::seconds;
  }
  if (name == "f") {
    return DeltaUnit::frames;
  }
  throw Error("unknown RPE delta unit '" + std::string(name) + "' (expected s or f)");
}

std::string_view delta_unit_name(DeltaUnit unit) {
  return unit == DeltaUnit::seconds ? "s" : "f";
}

std::size_t find_closest_index(std::span<const double> sorted, double value) {
  if (sorted.empty()) {
    throw Error("find_closest_index: empty list");
  }
  std::size_t beginning = 0;
  std::size_t end = sorted.size();
  std::size_t best = 0;
  double difference = std::abs(sorted[0] - value);
  while (beginning < end) {
    const std::size_t middle = (beginning + end) / 2;
    if (std::abs(sorted[middle] - value) < difference) {
      difference = std::abs(sorted[middle] - value);
      best = middle;
    }
    if (value == sorted[middle]) {
      return middle;
    }
    if (sorted[middle] > value) {
      end = middle;
    } else {
      beginning = middle + 1;
    }
  }
  return best;
}

RpeResult compute_rpe(const Trajectory& ground_truth, const Trajectory& estimate,
                      const RpeOptions& options) {
  const Trajectory gt = index_by_timestamp(ground_truth);
  const Trajectory est = index_by_timestamp(estimate);
  if (gt.size() < 2 || est.size() < 2) {
    throw Error("RPE: both trajectories need at least 2 poses (ground truth " +
                std::to_string(gt.size()) + ", estimate " + std::to_string(est.size()) + ")");
  }
  const auto gt_stamps = timestamps_of(gt);
  const auto est_stamps = timestamps_of(est);
  if (overlapping_estimate_stamps(gt_stamps, est_stamps, options.offset) < 2) {
    throw Error(
        "RPE: the timestamps overlap in fewer than 2 poses; are these the ground truth and "
        "estimate of the same sequence?");
  }

  std::vector<double> gt_intervals;
  gt_intervals.reserve(gt_stamps.size() - 1);
  for (std::size_t i = 1; i < gt_stamps.size(); ++i) {
    gt_intervals.push_back(gt_stamps[i] - gt_stamps[i - 1]);
  }
  // An estimate stamp further than two typical ground-truth intervals from its closest
  // ground-truth stamp has no ground truth to compare with.
  const double gt_max_time_difference = 2.0 * median_of(gt_intervals);

  std::vector<Eigen::Matrix4d> gt_matrices;
  gt_matrices.reserve(gt.size());
  for (const auto& pose : gt) {
    gt_matrices.push_back(pose.pose.matrix());
  }
  std::vector<Eigen::Matrix4d> est_matrices;
  est_matrices.reserve(est.size());
  for (const auto& pose : est) {
    est_matrices.push_back(pose.pose.matrix());
  }

  RpeResult result;
  result.options = options;
  std::vector<double> translation_errors;
  std::vector<double> rotation_errors;
  for (const auto& [i, j] : fixed_delta_pairs(est_stamps, options)) {
    const double est_0 = est_stamps[i] + options.offset;
    const double est_1 = est_stamps[j] + options.offset;
    const std::size_t gt_0 = find_closest_index(gt_stamps, est_0);
    const std::size_t gt_1 = find_closest_index(gt_stamps, est_1);
    if (std::abs(gt_stamps[gt_0] - est_0) > gt_max_time_difference ||
        std::abs(gt_stamps[gt_1] - est_1) > gt_max_time_difference) {
      continue;
    }
    // error44 = ominus(scale(ominus(E1, E0)), ominus(G1, G0)), term for term as the script.
    Eigen::Matrix4d estimate_motion = ominus(est_matrices[j], est_matrices[i]);
    estimate_motion.topRightCorner<3, 1>() *= options.scale;
    const Eigen::Matrix4d error =
        ominus(estimate_motion, ominus(gt_matrices[gt_1], gt_matrices[gt_0]));
    const double translation = error.topRightCorner<3, 1>().norm();
    const double rotation = rotation_angle(error) * 180.0 / std::numbers::pi;
    translation_errors.push_back(translation);
    rotation_errors.push_back(rotation);
    result.errors.push_back(
        {est_stamps[i], est_stamps[j], gt_stamps[gt_0], gt_stamps[gt_1], translation, rotation});
  }
  if (result.errors.size() < 2) {
    throw Error("RPE: only " + std::to_string(result.errors.size()) +
                " pose pairs found ground truth within " + std::to_string(gt_max_time_difference) +
                " s");
  }
  result.translation = compute_error_statistics(translation_errors);
  result.rotation_degrees = compute_error_statistics(rotation_errors);
  return result;
}

}  // namespace stillslam
