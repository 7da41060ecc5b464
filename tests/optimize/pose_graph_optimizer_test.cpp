#include "stillslam/optimize/pose_graph_optimizer.hpp"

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

constexpr int kLoopPoses = 40;

std::vector<SE3> circle_truth() {
  return test::circle_poses(kLoopPoses);
}

double mean_position_error(const PoseGraphProblem& graph, const std::vector<SE3>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (graph.nodes[i].T_world_camera.translation() - truth[i].translation()).norm();
  }
  return sum / static_cast<double>(truth.size());
}

double mean_rotation_error(const PoseGraphProblem& graph, const std::vector<SE3>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (graph.nodes[i].T_world_camera.inverse() * truth[i]).rotation_angle();
  }
  return sum / static_cast<double>(truth.size());
}

// Odometry edges with noise and a systematic drift (a yaw bias and a 2 % scale error per step),
// initial poses chained from that odometry, and one accurate loop edge from the last to the
// first pose.
PoseGraphProblem drifting_loop(const std::vector<SE3>& truth, std::mt19937& rng) {
  PoseGraphProblem graph;
  Matrix6d odometry_information = Matrix6d::Identity();
  odometry_information.diagonal() << 1e4, 1e4, 1e4, 1e5, 1e5, 1e5;  // ~1 cm, ~0.2 deg
  const SE3 yaw_bias(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.01)), Eigen::Vector3d::Zero());
  graph.nodes.push_back({truth[0], true});
  for (int i = 0; i + 1 < kLoopPoses; ++i) {
    const SE3 exact = truth[i].inverse() * truth[i + 1];
    SE3 measured = test::perturb(exact, 0.005, 0.002, rng) * yaw_bias;
    measured.set_translation(1.02 * measured.translation());
    graph.edges.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(i + 1), measured,
                           odometry_information});
    graph.nodes.push_back({graph.nodes.back().T_world_camera * measured, false});
  }
  graph.edges.push_back({kLoopPoses - 1, 0, truth[kLoopPoses - 1].inverse() * truth[0],
                         100.0 * odometry_information});
  return graph;
}

TEST(PoseGraphOptimizer, LoopEdgeRemovesMostOfTheDriftOnACircle) {
  std::mt19937 rng(31);
  const std::vector<SE3> truth = circle_truth();
  PoseGraphProblem graph = drifting_loop(truth, rng);
  const double position_before = mean_position_error(graph, truth);
  const double rotation_before = mean_rotation_error(graph, truth);

  const PoseGraphResult result = optimize_pose_graph(graph);

  const double position_after = mean_position_error(graph, truth);
  const double rotation_after = mean_rotation_error(graph, truth);
  std::cout << "[ pose graph ] mean position error " << position_before << " m -> "
            << position_after << " m, mean rotation error "
            << rotation_before * 180.0 / std::numbers::pi << " deg -> "
            << rotation_after * 180.0 / std::numbers::pi << " deg, cost " << result.initial_cost
            << " -> " << result.final_cost << " in " << result.iterations << " iterations\n";
  EXPECT_GT(position_before, 0.5);
  EXPECT_LT(position_after, 0.15 * position_before);
  EXPECT_LT(rotation_after, 0.15 * rotation_before);
  EXPECT_LT(result.final_cost, 1e-3 * result.initial_cost);
  EXPECT_EQ(graph.nodes[0].T_world_camera.matrix(), truth[0].matrix());
}

TEST(PoseGraphOptimizer, ExactMeasurementsRecoverTheTruthFromPerturbedNodes) {
  std::mt19937 rng(2);
  const std::vector<SE3> truth = circle_truth();
  PoseGraphProblem graph;
  for (int i = 0; i < kLoopPoses; ++i) {
    graph.nodes.push_back({i == 0 ? truth[0] : test::perturb(truth[i], 0.2, 0.1, rng), i == 0});
  }
  for (int i = 0; i < kLoopPoses; ++i) {
    const int j = (i + 1) % kLoopPoses;
    graph.edges.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j),
                           truth[i].inverse() * truth[j], Matrix6d::Identity()});
  }
  optimize_pose_graph(graph);
  EXPECT_LT(mean_position_error(graph, truth), 1e-6);
  EXPECT_LT(mean_rotation_error(graph, truth), 1e-6);
}

TEST(PoseGraphOptimizer, RejectsBadEdges) {
  PoseGraphProblem graph;
  graph.nodes.push_back({SE3(), true});
  graph.nodes.push_back({SE3(), false});
  graph.edges.push_back({0, 2, SE3(), Matrix6d::Identity()});
  EXPECT_THROW(optimize_pose_graph(graph), Error);
  graph.edges.front().to = 1;
  graph.edges.front().information = -Matrix6d::Identity();
  EXPECT_THROW(optimize_pose_graph(graph), Error);
}

}  // namespace
}  // namespace stillslam
