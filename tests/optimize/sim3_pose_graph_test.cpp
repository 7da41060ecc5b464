#include "stillslam/optimize/sim3_pose_graph.hpp"

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "optimize/synthetic_scene.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr int kScaleDriftPoses = 40;

std::vector<SE3> scale_drift_truth() {
  return test::circle_poses(kScaleDriftPoses);
}

double mean_position_error(const Sim3PoseGraphProblem& graph, const std::vector<SE3>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (graph.nodes[i].S_world_camera.translation() - truth[i].translation()).norm();
  }
  return sum / static_cast<double>(truth.size());
}

// A monocular map's drift: each odometry edge is the true relative motion with a little noise
// and a 2 % scale change (the next keyframe's map is 2 % larger, so the scale compounds to
// 1.02^39 = 2.2 around the loop), initial nodes chained from it, and one loop edge from the last
// keyframe to the first measured with the true relative pose at the scale the chain reached
// there: a loop closure observes how far the scale drifted.
Sim3PoseGraphProblem scale_drifting_loop(const std::vector<SE3>& truth, std::mt19937& rng) {
  Sim3PoseGraphProblem graph;
  graph.nodes.push_back({Sim3(1.0, truth[0]), true});
  for (int i = 0; i + 1 < kScaleDriftPoses; ++i) {
    const SE3 exact = truth[i].inverse() * truth[i + 1];
    const Sim3 measured(1.02, test::perturb(exact, 0.005, 0.002, rng));
    graph.edges.push_back(
        {static_cast<std::size_t>(i), static_cast<std::size_t>(i + 1), measured, 1.0});
    graph.nodes.push_back({graph.nodes.back().S_world_camera * measured, false});
  }
  // S_last_first with the truth's rigid motion: the loop measures the first keyframe at the
  // world's scale (1) from the last keyframe's frame: the relative scale 1 / s_last.
  const Sim3 last_to_first(1.0, truth[kScaleDriftPoses - 1].inverse() * truth[0]);
  graph.edges.push_back({kScaleDriftPoses - 1, 0, last_to_first, 1.0});
  return graph;
}

TEST(Sim3PoseGraph, LoopEdgeCorrectsTheScaleDriftOnACircle) {
  std::mt19937 rng(31);
  const std::vector<SE3> truth = scale_drift_truth();
  Sim3PoseGraphProblem graph = scale_drifting_loop(truth, rng);
  const double position_before = mean_position_error(graph, truth);
  const double last_scale_before = graph.nodes.back().S_world_camera.scale();

  const PoseGraphResult result = optimize_sim3_pose_graph(graph);

  const double position_after = mean_position_error(graph, truth);
  std::cout << "[ sim3 graph ] mean position error " << position_before << " m -> "
            << position_after << " m, last keyframe's scale " << last_scale_before << " -> "
            << graph.nodes.back().S_world_camera.scale() << ", cost " << result.initial_cost
            << " -> " << result.final_cost << " in " << result.iterations << " iterations\n";
  EXPECT_GT(position_before, 2.0);
  EXPECT_LT(position_after, 0.1 * position_before);
  EXPECT_GT(last_scale_before, 2.0);
  // The drift is spread over the loop: the scale steps stay near 1.02 except across the loop edge,
  // so the largest node scale is far below the 2.2 the chain reached.
  double largest_scale = 0.0;
  for (const Sim3PoseGraphNode& node : graph.nodes) {
    largest_scale = std::max(largest_scale, node.S_world_camera.scale());
  }
  EXPECT_LT(largest_scale, 1.6);
  EXPECT_LT(result.final_cost, 0.1 * result.initial_cost);
  EXPECT_EQ(graph.nodes[0].S_world_camera.matrix(), Sim3(1.0, truth[0]).matrix());
}

TEST(Sim3PoseGraph, ExactMeasurementsRecoverTheTruthFromPerturbedNodes) {
  std::mt19937 rng(2);
  const std::vector<SE3> truth = scale_drift_truth();
  std::vector<Sim3> truth_with_scale;
  for (int i = 0; i < kScaleDriftPoses; ++i) {
    truth_with_scale.emplace_back(1.0 + 0.01 * i, truth[i]);
  }
  Sim3PoseGraphProblem graph;
  for (int i = 0; i < kScaleDriftPoses; ++i) {
    const Sim3 start =
        i == 0 ? truth_with_scale[0]
               : Sim3(1.1 * truth_with_scale[i].scale(), test::perturb(truth[i], 0.2, 0.1, rng));
    graph.nodes.push_back({start, i == 0});
  }
  for (int i = 0; i < kScaleDriftPoses; ++i) {
    const int j = (i + 1) % kScaleDriftPoses;
    graph.edges.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j),
                           truth_with_scale[i].inverse() * truth_with_scale[j], 1.0});
  }
  optimize_sim3_pose_graph(graph);
  for (int i = 0; i < kScaleDriftPoses; ++i) {
    const Sim3& found = graph.nodes[i].S_world_camera;
    EXPECT_NEAR(found.scale(), truth_with_scale[i].scale(), 1e-6) << "node " << i;
    EXPECT_LT((found.translation() - truth[i].translation()).norm(), 1e-6) << "node " << i;
    EXPECT_LT(found.rotation().angularDistance(truth[i].rotation()), 1e-6) << "node " << i;
  }
}

TEST(Sim3PoseGraph, RejectsBadEdges) {
  Sim3PoseGraphProblem graph;
  graph.nodes.push_back({Sim3(), true});
  graph.nodes.push_back({Sim3(), false});
  graph.edges.push_back({0, 2, Sim3(), 1.0});
  EXPECT_THROW(optimize_sim3_pose_graph(graph), Error);
  graph.edges.front().to = 1;
  graph.edges.front().weight = 0.0;
  EXPECT_THROW(optimize_sim3_pose_graph(graph), Error);
}

}  // namespace
}  // namespace stillslam
