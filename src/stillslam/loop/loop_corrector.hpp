#pragma once
// Closing a verified loop (ORB-SLAM2's CorrectLoop: SE(3) for RGB-D/stereo, Sim(3) for
// monocular maps, ORB-SLAM sec. VI-D): the new keyframe and its neighbours jump to where the loop
// says they are, their landmarks follow, duplicate landmarks on both sides of the loop are fused,
// the essential graph (in the same group) spreads the correction over the rest of the map, and
// each landmark follows its reference keyframe's correction (in Sim(3): rescaled with it). The
// global bundle adjustment that polishes the result is the loop closer's to run.
#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/loop/loop_verifier.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam {

struct LoopCorrectionReport {
  std::size_t corrected_keyframes = 0;
  std::size_t graph_edges = 0;
  int fused = 0;
  double pose_graph_initial_cost = 0.0;
  double pose_graph_final_cost = 0.0;
};

// Mapping must be paused by the caller; takes the map's write lock itself.
LoopCorrectionReport correct_loop(Map& map, KeyFrame& keyframe, const VerifiedLoop& loop,
                                  const LoopSettings& settings);

}  // namespace stillslam
