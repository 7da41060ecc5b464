#include "stillslam/optimize/sim3_pose_graph.hpp"

#include <cmath>
#include <optional>
#include <string>

#include <ceres/autodiff_cost_function.h>
#include <ceres/problem.h>

#include "stillslam/optimize/pose_graph_solve.hpp"
#include "stillslam/optimize/sim3_parameters.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

struct Sim3EdgeResidual {
  Sim3 S_to_from_measured;  // S_ij^-1
  double sqrt_weight = 1.0;

  template <typename T>
  bool operator()(const T* world_from, const T* world_to, T* residual) const {
    const Sim3Of<T> S_wi = Sim3Of<T>::from(world_from);
    const Sim3Of<T> S_wj = Sim3Of<T>::from(world_to);
    const Sim3Of<T> error = Sim3Of<T>::from(S_to_from_measured) * (S_wi.inverse() * S_wj);
    error.error_vector(residual);
    for (int k = 0; k < 7; ++k) {
      residual[k] *= T(sqrt_weight);
    }
    return true;
  }
};

}  // namespace

PoseGraphResult optimize_sim3_pose_graph(Sim3PoseGraphProblem& problem,
                                         const PoseGraphOptions& options) {
  std::vector<Sim3Parameters> poses;
  poses.reserve(problem.nodes.size());
  for (const Sim3PoseGraphNode& node : problem.nodes) {
    poses.push_back(to_parameters(node.S_world_camera));
  }
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  Sim3Manifold manifold;
  std::vector<bool> node_used(poses.size(), false);
  for (std::size_t e = 0; e < problem.edges.size(); ++e) {
    const Sim3PoseGraphEdge& edge = problem.edges[e];
    check_edge_nodes("Sim(3) pose graph", e, edge.from, edge.to, poses.size());
    if (!(edge.weight > 0.0) || !std::isfinite(edge.weight)) {
      throw Error("Sim(3) pose graph: edge " + std::to_string(e) +
                  " has a weight that is not a positive number");
    }
    auto* cost = new ceres::AutoDiffCostFunction<Sim3EdgeResidual, 7, kSim3ParameterSize,
                                                 kSim3ParameterSize>(
        new Sim3EdgeResidual{edge.S_from_to.inverse(), std::sqrt(edge.weight)});
    ceres_problem.AddResidualBlock(cost, nullptr, poses[edge.from].data(), poses[edge.to].data());
    node_used[edge.from] = true;
    node_used[edge.to] = true;
  }
  std::vector<PoseGraphBlock> blocks;
  for (std::size_t n = 0; n < poses.size(); ++n) {
    blocks.push_back({poses[n].data(), node_used[n], problem.nodes[n].fixed});
  }
  const std::optional<PoseGraphResult> result =
      solve_pose_graph(ceres_problem, manifold, blocks, options);
  if (!result) {
    return {};
  }
  for (std::size_t n = 0; n < poses.size(); ++n) {
    if (!problem.nodes[n].fixed && node_used[n]) {
      problem.nodes[n].S_world_camera = sim3_from_parameters(poses[n].data());
    }
  }
  return *result;
}

}  // namespace stillslam
