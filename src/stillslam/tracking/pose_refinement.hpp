#pragma once
// Optimises a frame's pose against the landmarks matched to its keypoints and segments and
// marks the matches the optimiser rejects: ORB-SLAM2's Optimizer::PoseOptimization on our map
// types when only points are matched, YPL-SLAM's weighted point-line solve (eqs 8-12,
// optimize/point_line_pose_solver) when lines are matched too.
#include "stillslam/map/frame.hpp"
#include "stillslam/optimize/point_line_weights.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"

namespace stillslam {

// How the line terms enter the cost when lines are matched: eq 9's weights, eq 10's delta.
struct LineTerms {
  PointLineWeights weights;
  double huber_delta_px = PointLineWeightSettings{}.huber_delta_px;
};

// Returns the inlier count (points and lines); frame.pose() must hold the initial guess and is
// updated.
int refine_frame_pose(Frame& frame, const PoseOptimizerSettings& settings,
                      const LineTerms& line_terms = {});

// Clears the landmark of every outlier match (both kinds) and returns how many matches remain.
int discard_outlier_matches(Frame& frame);

}  // namespace stillslam
