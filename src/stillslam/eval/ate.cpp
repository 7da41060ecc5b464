#include "stillslam/eval/ate.hpp"

#include <Eigen/Core>
#include <string>

#include "stillslam/eval/timestamp_index.hpp"
#include "stillslam/io/tum_file_list.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
AteResult compute_ate(const Trajectory& ground_truth, const Trajectory& estimate,
                      const AteOptions& options) {
  const Trajectory gt = index_by_timestamp(ground_truth);
  const Trajectory est = index_by_timestamp(estimate);
  const auto gt_stamps = timestamps_of(gt);
  const auto est_stamps = timestamps_of(est);
  const auto matches =
      associate_timestamps(gt_stamps, est_stamps, options.offset, options.max_difference);
  if (matches.size() < 2) {
    throw Error("ATE: only " + std::to_string(matches.size()) +
                " pose pairs associate within max difference " +
                std::to_string(options.max_difference) +
                " s; are these the ground truth and estimate of the same sequence?");
  }

  Eigen::Matrix3Xd gt_positions(3, static_cast<Eigen::Index>(matches.size()));
  Eigen::Matrix3Xd est_positions(3, static_cast<Eigen::Index>(matches.size()));
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const auto column = static_cast<Eigen::Index>(i);
    gt_positions.col(column) = gt[matches[i].first].pose.translation();
    est_positions.col(column) = est[matches[i].second].pose.translation();
  }

  AteResult result;
  result.options = options;
  result.alignment = options.given_alignment
                         ? *options.given_alignment
                         : align_positions(est_positions, gt_positions, options.alignment);
  std::vector<double> errors;
  errors.reserve(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const auto column = static_cast<Eigen::Index>(i);
    const Eigen::Vector3d aligned = result.alignment * Eigen::Vector3d(est_positions.col(column));
    const double error = (aligned - gt_positions.col(column)).norm();
    errors.push_back(error);
    result.errors.push_back(
        {est[matches[i].second].timestamp, gt[matches[i].first].timestamp, error});
  }
  result.statistics = compute_error_statistics(errors);
  return result;
}

}  // namespace stillslam
