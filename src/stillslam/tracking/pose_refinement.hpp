#pragma once
// Optimises a frame's pose against the landmarks matched to its keypoints and marks the
// matches the optimiser rejects (ORB-SLAM2's Optimizer::PoseOptimization on our map types).
#include "stillslam/map/frame.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"

namespace stillslam {

// Returns the inlier count; frame.pose() must hold the initial guess and is updated.
int refine_frame_pose(Frame& frame, const PoseOptimizerSettings& settings);

// Clears the landmark of every outlier match and returns how many matches remain.
int discard_outlier_matches(Frame& frame);

}  // namespace stillslam
