#include "stillslam/mapping/global_bundle_adjustment.hpp"

#include <unordered_map>

#include "stillslam/mapping/local_bundle_adjustment.hpp"

namespace stillslam {

GlobalBundleAdjustmentReport adjust_whole_map(Map& map, const BundleAdjustmentOptions& options) {
  GlobalBundleAdjustmentReport report;
  const auto keyframes = map.keyframes();
  const auto points = map.points();
  if (keyframes.empty()) {
    return report;
  }
  BundleProblem problem;
  problem.camera = keyframes.front()->rig().camera;
  problem.bf = keyframes.front()->rig().bf;
  std::unordered_map<const KeyFrame*, std::size_t> keyframe_index;
  for (KeyFrame* keyframe : keyframes) {
    keyframe_index[keyframe] = problem.keyframes.size();
    problem.keyframes.push_back({keyframe->id(), keyframe->pose(), keyframe->id() == 0});
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    problem.points.push_back({points[p]->id(), points[p]->position(), false});
    for (const auto& [observer, index] : points[p]->observations()) {
      const auto it = keyframe_index.find(observer);
      if (it == keyframe_index.end()) {
        continue;
      }
      problem.observations.push_back(bundle_observation(*observer, index, it->second, p));
    }
  }
  const BundleAdjustmentResult result = global_bundle_adjust(problem, options);
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    keyframes[k]->set_pose(problem.keyframes[k].T_camera_world);
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    points[p]->set_position(problem.points[p].position_world);
    points[p]->update_normal_and_depth();
  }
  report.keyframes = problem.keyframes.size();
  report.points = problem.points.size();
  report.observations = problem.observations.size();
  report.outliers = result.outlier_observations.size();
  report.initial_cost = result.initial_cost;
  report.final_cost = result.final_cost;
  return report;
}

}  // namespace stillslam
