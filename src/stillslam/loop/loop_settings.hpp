#pragma once
// Parameters of loop closing, ORB-SLAM2's values as defaults.
#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/optimize/pose_graph_optimizer.hpp"
#include "stillslam/optimize/sim3_refinement.hpp"

namespace stillslam {

struct LoopSettings {
  bool enabled = true;
  // The loop transform's kind follows the sensor: SE(3) where depth fixes the scale (RGB-D,
  // stereo), Sim(3) for monocular maps, whose scale drifts (with_monocular_defaults).
  bool estimate_scale = false;
  Sim3RefinementSettings sim3_refinement;  // monocular only (ORB-SLAM's OptimizeSim3)
  int min_keyframes_between_loops = 10;    // no detection within 10 keyframes of the last loop
  int min_consistent_groups = 3;           // a candidate must recur in 3 consecutive keyframes
  int min_bow_matches = 20;                // landmark matches to attempt a transform
  int min_ransac_inliers = 20;
  int min_projection_matches = 40;  // matches after guided search to accept the loop
  float projection_radius = 10.0F;
  float fusion_radius = 4.0F;
  int essential_min_covisibility = 100;  // covisibility edges of the essential graph
  PoseGraphOptions pose_graph;
  bool global_bundle_adjustment = true;
  // Real time: the global BA runs on its own thread while tracking and mapping go on;
  // deterministic mode runs it in step (false).
  bool background_global_ba = false;
  BundleAdjustmentOptions global_ba{.first_pass_iterations = 10, .second_pass = false};
  // Merging two maps (loop/map_merger.hpp): the welding BA around the link, local mapping's
  // local BA passes (ORB-SLAM3 runs its welding BA with the same 5 + 10 iterations).
  BundleAdjustmentOptions welding_ba;
};

// Monocular: the loop transform is a similarity and the essential graph is optimised in Sim(3)
// (ORB-SLAM sec. VI-B, VI-D; Strasdat et al. 2010).
inline LoopSettings with_monocular_defaults(LoopSettings settings) {
  settings.estimate_scale = true;
  return settings;
}

}  // namespace stillslam
