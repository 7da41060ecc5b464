#pragma once
// Absolute trajectory error, reproducing TUM's evaluate_ate.py: associate the two trajectories
// by timestamp (associate.py), align the estimate's positions onto the ground truth's in
// closed form, and summarise the per-pair position error after alignment.
#include <optional>
#include <vector>

#include "stillslam/eval/alignment.hpp"
#include "stillslam/eval/error_statistics.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

struct AteOptions {
  double max_difference = 0.02;  // s, evaluate_ate.py --max_difference
  double offset = 0.0;           // s, added to the estimate's stamps (--offset)
  Alignment alignment = Alignment::se3;
  // When set, used as the alignment instead of fitting one (`alignment` is then ignored): e.g.
  // another run's, to score a run that continued in that run's frame (a loaded map) without
  // re-aligning it on its own.
  std::optional<Sim3> given_alignment;
};

struct AteFrameError {
  double timestamp = 0.0;     // the estimate's stamp
  double gt_timestamp = 0.0;  // the associated ground-truth stamp
  double error = 0.0;         // metres, |gt - T_align * est| of the positions
};

struct AteResult {
  AteOptions options;
  ErrorStatistics statistics;         // metres
  Sim3 alignment;                     // maps estimate positions into the ground-truth frame
  std::vector<AteFrameError> errors;  // one per associated pair, by ground-truth stamp
};

// Both trajectories are viewed like the TUM tools' dicts (index_by_timestamp). Throws
// stillslam::Error when fewer than 2 pairs associate.
AteResult compute_ate(const Trajectory& ground_truth, const Trajectory& estimate,
                      const AteOptions& options = {});

}  // namespace stillslam
