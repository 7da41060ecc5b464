#pragma once
// Parameters of local mapping, ORB-SLAM2's values as defaults.
#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/solve/triangulation.hpp"

namespace stillslam {

struct MappingSettings {
  // Recent-landmark culling: a new landmark must be found in at least this fraction of the
  // frames that should have seen it, and by min_observations keyframes within 2 keyframes.
  double min_found_ratio = 0.25;
  // A landmark whose match tracking rejected in this many consecutive frames has moved and is
  // culled however old it is (dynamic scenes: the map keeps only what stays still).
  int moved_after_rejections = 3;
  int min_observations = 3;           // RGB-D/stereo: 3 (monocular: 2)
  int triangulation_neighbours = 10;  // best covisibles to triangulate against (mono: 20)
  solve::TriangulationSettings triangulation;
  // Monocular: a neighbour whose baseline is below this fraction of its median scene depth is
  // too close to triangulate against (ORB-SLAM2's CreateNewMapPoints: 0.01).
  double min_baseline_to_depth = 0.01;
  int fusion_neighbours = 10;        // first-order neighbours for fusion
  int fusion_second_neighbours = 5;  // their best covisibles added
  float fusion_radius = 3.0F;
  BundleAdjustmentOptions local_ba;
  // Keyframe culling: a keyframe is redundant when this fraction of its landmarks are seen by
  // at least `redundant_observers` other keyframes at the same or a finer scale.
  double redundant_fraction = 0.9;
  int redundant_observers = 3;
  // When the run ends: one global bundle adjustment of the whole map (robust pass, then the
  // outlier test). Local BA has already converged on most of it, so it mostly settles the
  // keyframes at the edges of the last local windows.
  bool final_global_ba = true;
  BundleAdjustmentOptions final_ba{.first_pass_iterations = 20, .second_pass = false};
};

// ORB-SLAM2's monocular values where they differ from RGB-D/stereo: landmarks need only two
// keyframes (no depth confirms them), and more neighbours are triangulated against.
inline MappingSettings with_monocular_defaults(MappingSettings settings) {
  settings.min_observations = 2;
  settings.triangulation_neighbours = 20;
  return settings;
}

}  // namespace stillslam
