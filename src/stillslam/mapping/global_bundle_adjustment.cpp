#include "stillslam/mapping/global_bundle_adjustment.hpp"

#include <deque>
#include <unordered_map>

#include "stillslam/mapping/local_bundle_adjustment.hpp"

namespace stillslam {

WholeMapProblem whole_map_problem(const Map& map) {
  WholeMapProblem whole;
  whole.keyframes = map.keyframes();
  whole.points = map.points();
  if (whole.keyframes.empty()) {
    return whole;
  }
  BundleProblem& problem = whole.problem;
  problem.camera = whole.keyframes.front()->rig().camera;
  problem.bf = whole.keyframes.front()->rig().bf;
  std::unordered_map<const KeyFrame*, std::size_t> keyframe_index;
  for (KeyFrame* keyframe : whole.keyframes) {
    keyframe_index[keyframe] = problem.keyframes.size();
    problem.keyframes.push_back({keyframe->id(), keyframe->pose(), keyframe->anchors_map()});
  }
  for (std::size_t p = 0; p < whole.points.size(); ++p) {
    const MapPoint* point = whole.points[p];
    problem.points.push_back({point->id(), point->position(), false});
    for (const auto& [observer, index] : point->observations()) {
      const auto it = keyframe_index.find(observer);
      if (it == keyframe_index.end()) {
        continue;
      }
      problem.observations.push_back(bundle_observation(*observer, index, it->second, p));
    }
  }
  return whole;
}

void apply_whole_map_solution(Map& map, const WholeMapProblem& solved) {
  std::unordered_map<const KeyFrame*, SE3> solved_pose;
  for (std::size_t k = 0; k < solved.keyframes.size(); ++k) {
    if (!solved.keyframes[k]->is_bad()) {
      solved_pose.emplace(solved.keyframes[k], solved.problem.keyframes[k].T_camera_world);
    }
  }
  // New poses, walking the spanning tree down from the first keyframe so that every new
  // keyframe's parent is placed before it: T_child' = T_child T_parent^-1 T_parent'.
  std::unordered_map<const KeyFrame*, SE3> new_pose(solved_pose.begin(), solved_pose.end());
  std::deque<KeyFrame*> open;
  if (KeyFrame* origin = map.origin(); origin != nullptr && new_pose.contains(origin)) {
    open.push_back(origin);
  }
  while (!open.empty()) {
    const KeyFrame* parent = open.front();
    open.pop_front();
    for (KeyFrame* child : parent->children()) {
      if (child->is_bad()) {
        continue;
      }
      if (!new_pose.contains(child)) {
        new_pose.emplace(child, child->pose() * parent->pose_inverse() * new_pose.at(parent));
      }
      open.push_back(child);
    }
  }
  std::unordered_map<const KeyFrame*, SE3> old_pose;
  for (KeyFrame* keyframe : map.keyframes()) {
    if (const auto it = new_pose.find(keyframe); it != new_pose.end()) {
      old_pose.emplace(keyframe, keyframe->pose());
      keyframe->set_pose(it->second);
    }
  }

  std::unordered_map<const MapPoint*, Eigen::Vector3d> solved_position;
  for (std::size_t p = 0; p < solved.points.size(); ++p) {
    solved_position.emplace(solved.points[p], solved.problem.points[p].position_world);
  }
  for (MapPoint* point : map.points()) {
    if (const auto it = solved_position.find(point); it != solved_position.end()) {
      point->set_position(it->second);
    } else if (const KeyFrame* reference = point->reference_keyframe();
               reference != nullptr && old_pose.contains(reference)) {
      // Same place in its reference keyframe's camera: X' = T_rw'^-1 T_rw X.
      point->set_position(reference->pose_inverse() * (old_pose.at(reference) * point->position()));
    } else {
      continue;
    }
    point->update_normal_and_depth();
  }
}

GlobalBundleAdjustmentReport solve_whole_map(WholeMapProblem& whole,
                                             const BundleAdjustmentOptions& options) {
  GlobalBundleAdjustmentReport report;
  report.keyframes = whole.problem.keyframes.size();
  report.points = whole.problem.points.size();
  report.observations = whole.problem.observations.size();
  if (whole.keyframes.empty()) {
    return report;
  }
  const BundleAdjustmentResult result = global_bundle_adjust(whole.problem, options);
  report.outliers = result.outlier_observations.size();
  report.initial_cost = result.initial_cost;
  report.final_cost = result.final_cost;
  report.aborted = result.aborted;
  return report;
}

GlobalBundleAdjustmentReport adjust_whole_map(Map& map, const BundleAdjustmentOptions& options) {
  WholeMapProblem whole = whole_map_problem(map);
  const GlobalBundleAdjustmentReport report = solve_whole_map(whole, options);
  apply_whole_map_solution(map, whole);
  return report;
}

}  // namespace stillslam
