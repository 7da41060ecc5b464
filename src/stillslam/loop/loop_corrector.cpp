#include "stillslam/loop/loop_corrector.hpp"

#include <map>
#include <set>
#include <unordered_map>

#include "stillslam/geometry/scale_free_pose.hpp"
#include "stillslam/mapping/local_bundle_adjustment.hpp"
#include "stillslam/matching/landmark_matcher.hpp"
#include "stillslam/optimize/sim3_pose_graph.hpp"

namespace stillslam {
namespace {

using PoseMap = std::map<KeyFrame*, SE3, ById<KeyFrame>>;
using NeighbourSets = std::map<KeyFrame*, KeyframeSet, ById<KeyFrame>>;

using SimilarityMap = std::map<KeyFrame*, Sim3, ById<KeyFrame>>;

// Moves the window around the keyframe to the loop's side, carrying its landmarks along. With a
// similarity (monocular) each member's corrected pose is S_iw' = T_ic S_cw' and its landmarks
// move by S_iw'^-1 T_iw, which rescales them (ORB-SLAM sec. VI-D); the member keeps the rigid
// pose scale_free_pose(S_iw'). `corrected` keeps the similarities for the pose graph.
void correct_window(KeyFrame& keyframe, const Sim3& corrected_S_cw,
                    const std::vector<KeyFrame*>& window, SimilarityMap& corrected,
                    PoseMap& original) {
  const Sim3 keyframe_wc(1.0, keyframe.pose_inverse());
  for (KeyFrame* member : window) {
    original[member] = member->pose();
    // The member keeps its pose relative to the keyframe: S_iw' = T_ic S_cw'.
    corrected[member] = Sim3(1.0, member->pose()) * keyframe_wc * corrected_S_cw;
  }
  for (KeyFrame* member : window) {
    const Sim3 correction =
        corrected[member].inverse() * Sim3(1.0, original[member]);  // old world -> new
    for (MapPoint* point : member->landmarks()) {
      if (point == nullptr || point->is_bad() ||
          point->corrected_by_keyframe == keyframe.id() + 1) {
        continue;
      }
      point->set_position(correction * point->position());
      point->corrected_by_keyframe = keyframe.id() + 1;
    }
    member->set_pose(scale_free_pose(corrected[member]));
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
// the loop created. Edges measure relative poses before the correction, except the new links
// (use_current). The same graph is solved in SE(3) or in Sim(3).
struct EssentialEdge {
  std::size_t from = 0;
  std::size_t to = 0;
  bool use_current = false;
};

std::vector<EssentialEdge> essential_edges(
    const std::vector<KeyFrame*>& keyframes, const NeighbourSets& new_links,
    const LoopSettings& settings, const std::unordered_map<const KeyFrame*, std::size_t>& node_of) {
  std::vector<EssentialEdge> edges;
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
    edges.push_back({ia->second, ib->second, use_current});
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
  return edges;
}

bool is_fixed(const KeyFrame* keyframe, const KeyFrame& fixed) {
  return keyframe == &fixed || keyframe->anchors_map();
}

// RGB-D / stereo: nodes T_world_camera.
PoseGraphProblem rigid_graph(const std::vector<KeyFrame*>& keyframes,
                             const std::vector<EssentialEdge>& edges, const PoseMap& original,
                             const KeyFrame& fixed) {
  PoseGraphProblem problem;
  std::vector<SE3> before;
  for (KeyFrame* keyframe : keyframes) {
    problem.nodes.push_back({keyframe->pose_inverse(), is_fixed(keyframe, fixed)});
    const auto it = original.find(keyframe);
    before.push_back(it != original.end() ? it->second.inverse() : keyframe->pose_inverse());
  }
  for (const EssentialEdge& edge : edges) {
    const SE3 from = edge.use_current ? problem.nodes[edge.from].T_world_camera : before[edge.from];
    const SE3 to = edge.use_current ? problem.nodes[edge.to].T_world_camera : before[edge.to];
    problem.edges.push_back({edge.from, edge.to, from.inverse() * to, Matrix6d::Identity()});
  }
  return problem;
}

// Monocular: nodes S_world_camera; the window starts from its similarities, the rest at scale 1.
Sim3PoseGraphProblem similarity_graph(const std::vector<KeyFrame*>& keyframes,
                                      const std::vector<EssentialEdge>& edges,
                                      const PoseMap& original, const SimilarityMap& corrected,
                                      const KeyFrame& fixed) {
  Sim3PoseGraphProblem problem;
  std::vector<Sim3> before;
  for (KeyFrame* keyframe : keyframes) {
    const auto window = corrected.find(keyframe);
    const Sim3 current =
        window != corrected.end() ? window->second.inverse() : Sim3(1.0, keyframe->pose_inverse());
    problem.nodes.push_back({current, is_fixed(keyframe, fixed)});
    const auto it = original.find(keyframe);
    before.push_back(it != original.end() ? Sim3(1.0, it->second.inverse()) : current);
  }
  for (const EssentialEdge& edge : edges) {
    const Sim3 from =
        edge.use_current ? problem.nodes[edge.from].S_world_camera : before[edge.from];
    const Sim3 to = edge.use_current ? problem.nodes[edge.to].S_world_camera : before[edge.to];
    problem.edges.push_back({edge.from, edge.to, from.inverse() * to, 1.0});
  }
  return problem;
}

// Solves the essential graph in the sensor's group, sets every keyframe's pose and returns each
// one's S_world_camera after the solve (scale 1 for the rigid graph).
SimilarityMap solve_essential_graph(const std::vector<KeyFrame*>& keyframes,
                                    const std::vector<EssentialEdge>& edges,
                                    const PoseMap& original, const SimilarityMap& corrected,
                                    const KeyFrame& fixed, const LoopSettings& settings,
                                    LoopCorrectionReport& report) {
  SimilarityMap solved_wc;
  PoseGraphResult result;
  if (settings.estimate_scale) {
    Sim3PoseGraphProblem graph = similarity_graph(keyframes, edges, original, corrected, fixed);
    result = optimize_sim3_pose_graph(graph, settings.pose_graph);
    for (std::size_t n = 0; n < keyframes.size(); ++n) {
      const Sim3& S_wc = graph.nodes[n].S_world_camera;
      keyframes[n]->set_pose(scale_free_pose(S_wc.inverse()));
      solved_wc[keyframes[n]] = S_wc;
    }
  } else {
    PoseGraphProblem graph = rigid_graph(keyframes, edges, original, fixed);
    result = optimize_pose_graph(graph, settings.pose_graph);
    for (std::size_t n = 0; n < keyframes.size(); ++n) {
      keyframes[n]->set_pose(graph.nodes[n].T_world_camera.inverse());
      solved_wc[keyframes[n]] = Sim3(1.0, keyframes[n]->pose_inverse());
    }
  }
  report.pose_graph_initial_cost = result.initial_cost;
  report.pose_graph_final_cost = result.final_cost;
  return solved_wc;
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
  SimilarityMap corrected;
  PoseMap original;
  correct_window(keyframe, loop.corrected_S_cw, window, corrected, original);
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

  // Spread the correction: every keyframe's pose, then each landmark with its reference
  // (x' = S_wr' S_rw x: rescaled along with its reference keyframe in a monocular map).
  const auto keyframes = map.keyframes();
  SimilarityMap before_graph;
  std::unordered_map<const KeyFrame*, std::size_t> node_of;
  for (KeyFrame* k : keyframes) {
    const auto window_member = corrected.find(k);
    before_graph[k] =
        window_member != corrected.end() ? window_member->second : Sim3(1.0, k->pose());
    const std::size_t node = node_of.size();
    node_of[k] = node;
  }
  const std::vector<EssentialEdge> edges = essential_edges(keyframes, new_links, settings, node_of);
  report.graph_edges = edges.size();
  const SimilarityMap solved_wc = solve_essential_graph(keyframes, edges, original, corrected,
                                                        *loop.candidate, settings, report);
  for (MapPoint* point : map.points()) {
    KeyFrame* reference = point->reference_keyframe();
    // A landmark the window moved is in its corrected frame already: it follows its reference
    // only when that was in the window (the others' start poses are not what it was moved by).
    const bool moved_by_window = point->corrected_by_keyframe == keyframe.id() + 1;
    if (reference != nullptr && before_graph.contains(reference) &&
        (!moved_by_window || corrected.contains(reference))) {
      const Sim3 change = solved_wc.at(reference) * before_graph.at(reference);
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
