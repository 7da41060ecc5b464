#include "stillslam/loop/loop_corrector.hpp"

#include <map>
#include <set>
#include <unordered_map>

#include "stillslam/mapping/local_bundle_adjustment.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {
namespace {

using PoseMap = std::map<KeyFrame*, SE3, ById<KeyFrame>>;
using NeighbourSets = std::map<KeyFrame*, KeyframeSet, ById<KeyFrame>>;

// Moves the window around the keyframe to the loop's side, carrying its landmarks along.
void correct_window(KeyFrame& keyframe, const SE3& corrected_pose_cw,
                    const std::vector<KeyFrame*>& window, PoseMap& corrected, PoseMap& original) {
  const SE3 keyframe_wc = keyframe.pose_inverse();
  for (KeyFrame* member : window) {
    original[member] = member->pose();
    // The member keeps its pose relative to the keyframe: T_iw' = T_ic T_cw'.
    corrected[member] = member->pose() * keyframe_wc * corrected_pose_cw;
  }
  for (KeyFrame* member : window) {
    const SE3 correction = corrected[member].inverse() * original[member];  // old world -> new
    for (MapPoint* point : member->landmarks()) {
      if (point == nullptr || point->is_bad() ||
          point->corrected_by_keyframe == keyframe.id() + 1) {
        continue;
      }
      point->set_position(correction * point->position());
      point->corrected_by_keyframe = keyframe.id() + 1;
    }
    member->set_pose(corrected[member]);
  }
  for (KeyFrame* member : window) {
    for (MapPoint* point : member->landmarks()) {
      if (point != nullptr && !point->is_bad()) {
        point->update_normal_and_depth();
      }
    }
  }
}

// The loop's landmarks replace the keyframe's duplicates, and are fused into the window.
int fuse_loop_landmarks(KeyFrame& keyframe, const VerifiedLoop& loop,
                        const std::vector<KeyFrame*>& window, const LoopSettings& settings) {
  int fused = 0;
  for (std::size_t i = 0; i < loop.matches.size(); ++i) {
    MapPoint* loop_point = loop.matches[i];
    if (loop_point == nullptr || loop_point->is_bad()) {
      continue;
    }
    MapPoint* own = keyframe.landmark(i);
    if (own != nullptr && !own->is_bad()) {
      if (own != loop_point) {
        own->replace_with(loop_point);
        ++fused;
      }
    } else if (!loop_point->is_observed_by(&keyframe)) {
      keyframe.set_landmark(i, loop_point);
      loop_point->add_observation(&keyframe, i);
      loop_point->compute_distinctive_descriptor();
      ++fused;
    }
  }
  const LandmarkMatcher matcher;
  for (KeyFrame* member : window) {
    fused += matcher.fuse(*member, loop.loop_landmarks, settings.fusion_radius);
  }
  return fused;
}

// ORB-SLAM2's essential graph: spanning tree, loop edges, strong covisibility, and the new links
// the loop created. Edges measure relative poses before the correction, except the new links.
PoseGraphProblem essential_graph(const std::vector<KeyFrame*>& keyframes,
                                 const NeighbourSets& new_links, const PoseMap& original,
                                 const KeyFrame& fixed, const LoopSettings& settings,
                                 std::unordered_map<const KeyFrame*, std::size_t>& node_of) {
  PoseGraphProblem problem;
  std::vector<SE3> before(keyframes.size());
  for (KeyFrame* keyframe : keyframes) {
    node_of[keyframe] = problem.nodes.size();
    problem.nodes.push_back(
        {keyframe->pose_inverse(), keyframe == &fixed || keyframe->anchors_map()});
    const auto it = original.find(keyframe);
    before[node_of[keyframe]] =
        it != original.end() ? it->second.inverse() : keyframe->pose_inverse();
  }
  std::set<std::pair<std::size_t, std::size_t>> added;
  const auto add_edge = [&](const KeyFrame* a, const KeyFrame* b, bool use_current) {
    const auto ia = node_of.find(a);
    const auto ib = node_of.find(b);
    if (ia == node_of.end() || ib == node_of.end() || ia->second == ib->second) {
      return;
    }
    const auto key = std::minmax(ia->second, ib->second);
    if (!added.insert(key).second) {
      return;
    }
    const SE3 from = use_current ? problem.nodes[ia->second].T_world_camera : before[ia->second];
    const SE3 to = use_current ? problem.nodes[ib->second].T_world_camera : before[ib->second];
    problem.edges.push_back({ia->second, ib->second, from.inverse() * to, Matrix6d::Identity()});
  };
  for (const auto& [keyframe, links] : new_links) {
    for (const KeyFrame* other : links) {
      add_edge(keyframe, other, true);
    }
  }
  for (const KeyFrame* keyframe : keyframes) {
    if (keyframe->parent() != nullptr) {
      add_edge(keyframe, keyframe->parent(), false);
    }
    for (const KeyFrame* other : keyframe->loop_edges()) {
      add_edge(keyframe, other, false);
    }
    for (const KeyFrame* other :
         keyframe->covisibles_with_weight_at_least(settings.essential_min_covisibility)) {
      add_edge(keyframe, other, false);
    }
  }
  return problem;
}

}  // namespace

LoopCorrectionReport correct_loop(Map& map, KeyFrame& keyframe, const VerifiedLoop& loop,
                                  const LoopSettings& settings) {
  LoopCorrectionReport report;
  const auto lock = map.write_lock();
  keyframe.update_connections();
  std::vector<KeyFrame*> window = keyframe.covisibles();
  window.push_back(&keyframe);

  NeighbourSets neighbours_before;
  for (KeyFrame* member : window) {
    const auto covisibles = member->covisibles();
    neighbours_before[member] = {covisibles.begin(), covisibles.end()};
  }
  PoseMap corrected;
  PoseMap original;
  correct_window(keyframe, loop.corrected_pose_cw, window, corrected, original);
  report.corrected_keyframes = window.size();
  report.fused = fuse_loop_landmarks(keyframe, loop, window, settings);

  // The links across the loop: neighbours each window member gained by the fusion.
  NeighbourSets new_links;
  const KeyframeSet window_set(window.begin(), window.end());
  for (KeyFrame* member : window) {
    member->update_connections();
    for (KeyFrame* neighbour : member->covisibles()) {
      if (!neighbours_before[member].contains(neighbour) && !window_set.contains(neighbour)) {
        new_links[member].insert(neighbour);
      }
    }
  }

  // Spread the correction: every keyframe's pose, then each landmark with its reference.
  const auto keyframes = map.keyframes();
  PoseMap before_graph;
  for (KeyFrame* k : keyframes) {
    before_graph[k] = k->pose();
  }
  std::unordered_map<const KeyFrame*, std::size_t> node_of;
  PoseGraphProblem graph =
      essential_graph(keyframes, new_links, original, *loop.candidate, settings, node_of);
  report.graph_edges = graph.edges.size();
  const PoseGraphResult result = optimize_pose_graph(graph, settings.pose_graph);
  report.pose_graph_initial_cost = result.initial_cost;
  report.pose_graph_final_cost = result.final_cost;
  for (KeyFrame* k : keyframes) {
    k->set_pose(graph.nodes[node_of.at(k)].T_world_camera.inverse());
  }
  for (MapPoint* point : map.points()) {
    if (point->corrected_by_keyframe == keyframe.id() + 1) {
      // Already moved with the window; the window moved again in the graph: follow its reference.
      KeyFrame* reference = point->reference_keyframe();
      if (reference != nullptr && corrected.contains(reference)) {
        const SE3 change = reference->pose_inverse() * corrected.at(reference);
        point->set_position(change * point->position());
      }
    } else if (KeyFrame* reference = point->reference_keyframe();
               reference != nullptr && before_graph.contains(reference)) {
      const SE3 change = reference->pose_inverse() * before_graph.at(reference);
      point->set_position(change * point->position());
    }
    point->update_normal_and_depth();
  }
  keyframe.add_loop_edge(loop.candidate);
  loop.candidate->add_loop_edge(&keyframe);
  map.notify_big_change();
  return report;
}

}  // namespace stillslam
