#pragma once
// Global bundle adjustment of the whole map (ORB-SLAM2's GlobalBundleAdjustemnt): every
// keyframe and landmark moves except the first keyframe, which fixes the gauge. It runs after a
// loop is closed (inline in deterministic mode, on a thread of its own in real time, see
// loop/background_global_adjustment.hpp) and, when asked, once more at the end of a run.
//
// The three steps are separate so that the solve can run without any lock: copy the map into a
// problem under the read lock, solve, write the solution back under the write lock.
#include <vector>

#include "stillslam/map/map.hpp"
#include "stillslam/optimize/bundle_adjuster.hpp"

namespace stillslam {

// The whole map as a bundle problem, with the map objects its variables came from.
struct WholeMapProblem {
  BundleProblem problem;
  std::vector<KeyFrame*> keyframes;  // problem.keyframes[k] is keyframes[k]
  std::vector<MapPoint*> points;     // problem.points[p] is points[p]
  std::vector<MapLine*> lines;       // problem.lines[l] is lines[l]
};

// The caller holds at least the map's read lock.
WholeMapProblem whole_map_problem(const Map& map);

// Writes a solved problem back; the caller holds the write lock. Keyframes and landmarks made
// since the problem was copied (the solve ran in the background) move along with what they hang
// from, as in ORB-SLAM2's RunGlobalBundleAdjustment: a new keyframe keeps its pose relative to
// its spanning-tree parent, a new landmark its position relative to its reference keyframe.
// Objects that went bad meanwhile are left alone.
void apply_whole_map_solution(Map& map, const WholeMapProblem& solved);

struct GlobalBundleAdjustmentReport {
  std::size_t keyframes = 0;
  std::size_t points = 0;
  std::size_t lines = 0;
  std::size_t observations = 0;  // of both kinds
  std::size_t outliers = 0;      // observations failing the final chi-square / depth test
  double initial_cost = 0.0;
  double final_cost = 0.0;
  bool aborted = false;  // the options' stop flag ended the solve
};

// Solves `problem` in place.
GlobalBundleAdjustmentReport solve_whole_map(WholeMapProblem& problem,
                                             const BundleAdjustmentOptions& options);

// The three steps in one go; the caller holds the write lock.
GlobalBundleAdjustmentReport adjust_whole_map(Map& map, const BundleAdjustmentOptions& options);

}  // namespace stillslam
