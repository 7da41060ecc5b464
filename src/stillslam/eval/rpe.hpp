#pragma once
// Relative pose error, reproducing TUM's evaluate_rpe.py with --fixed_delta: pairs (i, j) of
// the estimate delta apart, each end matched to its closest ground-truth stamp (and dropped
// when that is more than two median ground-truth intervals away), error
//   E = (P_i^-1 P_j) (Q_i^-1 Q_j)^-1   (the script's ominus(ominus(P_j, P_i), ominus(Q_j, Q_i)))
// with P the estimate and Q the ground truth; translation |t(E)|, rotation
// arccos((trace R(E) - 1) / 2). Every pair is evaluated, as with --max_pairs 0: the script's
// random down-sampling above 10000 pairs is not reproduced.
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "stillslam/eval/error_statistics.hpp"
#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

enum class DeltaUnit {
  seconds,  // "s": pairs are delta seconds apart on the estimate's stamps
  frames,   // "f": pairs are delta entries apart in the estimate's sorted stamp list
};

// "s" / "f"; anything else throws stillslam::Error naming the value.
DeltaUnit parse_delta_unit(std::string_view name);
std::string_view delta_unit_name(DeltaUnit unit);

struct RpeOptions {
  double delta = 1.0;                   // --delta
  DeltaUnit unit = DeltaUnit::seconds;  // --delta_unit
  double offset = 0.0;                  // s, added to the estimate's stamps (--offset)
  double scale = 1.0;                   // applied to the estimate's relative translations
};

struct RelativePoseError {
  double est_timestamp_0 = 0.0;
  double est_timestamp_1 = 0.0;
  double gt_timestamp_0 = 0.0;
  double gt_timestamp_1 = 0.0;
  double translation = 0.0;  // metres
  double rotation_degrees = 0.0;
};

struct RpeResult {
  RpeOptions options;
  ErrorStatistics translation;       // metres
  ErrorStatistics rotation_degrees;  // degrees (all six figures, the median included)
  std::vector<RelativePoseError> errors;
};

// evaluate_rpe.py's find_closest_index: a binary search over a sorted list that keeps the
// closest entry it visits and returns an exact hit at once. The search visits both neighbours
// of `value`, so this is the closest entry; of two equally close ones it returns the one
// visited first (index 0 if it is one of them), which the RPE pairing depends on.
std::size_t find_closest_index(std::span<const double> sorted, double value);

// Both trajectories are viewed like the TUM tools' dicts (index_by_timestamp). Throws
// stillslam::Error when the stamps overlap in fewer than 2 poses or fewer than 2 pairs remain.
RpeResult compute_rpe(const Trajectory& ground_truth, const Trajectory& estimate,
                      const RpeOptions& options = {});

}  // namespace stillslam
