#include "stillslam/mapping/global_bundle_adjustment.hpp"

#include <deque>
#include <unordered_map>

#include "stillslam/mapping/local_bundle_adjustment.hpp"

namespace stillslam {

WholeMapProblem whole_map_problem(const Map& map) {
  WholeMapProblem whole;
  whole.keyframes = map.keyframes();
  whole.points = map.points();
  whole.lines = map.lines();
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
  for (MapPoint* point : whole.points) {
    add_landmark_to_problem<MapPoint>(point, keyframe_index, problem, nullptr);
  }
  for (MapLine* line : whole.lines) {
    add_landmark_to_problem<MapLine>(line, keyframe_index, problem, nullptr);
  }
  return whole;
}

namespace {

// Solved landmarks (of one kind) take their solution; ones made since the problem was copied
// keep their place in their reference keyframe's camera, X' = T_rw'^-1 T_rw X (`move` is given
// T_rw'^-1 and T_rw).
template <typename Landmark, typename Solution, typename Move>
void place_landmarks(const std::vector<Landmark*>& current,
                     const std::vector<Landmark*>& solved_landmarks,
                     const std::vector<Solution>& solutions,
                     const std::unordered_map<const KeyFrame*, SE3>& old_pose, Move move) {
  std::unordered_map<const Landmark*, const Solution*> solution_of;
  for (std::size_t i = 0; i < solved_landmarks.size(); ++i) {
    solution_of.emplace(solved_landmarks[i], &solutions[i]);
  }
  for (Landmark* landmark : current) {
    if (const auto it = solution_of.find(landmark); it != solution_of.end()) {
      apply_solution(*landmark, *it->second);
    } else if (const KeyFrame* reference = landmark->reference_keyframe();
               reference != nullptr && old_pose.contains(reference)) {
      move(*landmark, reference->pose_inverse(), old_pose.at(reference));
    }
  }
}

}  // namespace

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

  place_landmarks(map.points(), solved.points, solved.problem.points, old_pose,
                  [](MapPoint& point, const SE3& new_inverse, const SE3& old) {
                    point.set_position(new_inverse * (old * point.position()));
                    point.update_normal_and_depth();
                  });
  place_landmarks(
      map.lines(), solved.lines, solved.problem.lines, old_pose,
      [](MapLine& line, const SE3& new_inverse, const SE3& old) {
        const LineSegment3d& segment = line.segment();
        line.set_segment({new_inverse * (old * segment.start), new_inverse * (old * segment.end)});
      });
}

GlobalBundleAdjustmentReport solve_whole_map(WholeMapProblem& whole,
                                             const BundleAdjustmentOptions& options) {
  GlobalBundleAdjustmentReport report;
  report.keyframes = whole.problem.keyframes.size();
  report.points = whole.problem.points.size();
  report.lines = whole.problem.lines.size();
  report.observations = whole.problem.observations.size() + whole.problem.line_observations.size();
  if (whole.keyframes.empty()) {
    return report;
  }
  const BundleAdjustmentResult result = global_bundle_adjust(whole.problem, options);
  report.outliers = result.outlier_observations.size() + result.outlier_line_observations.size();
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
