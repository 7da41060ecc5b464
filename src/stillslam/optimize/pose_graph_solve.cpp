#include "stillslam/optimize/pose_graph_solve.hpp"

#include <string>

#include <ceres/solver.h>

#include "stillslam/util/error.hpp"

namespace stillslam {

void check_edge_nodes(const char* graph, std::size_t edge, std::size_t from, std::size_t to,
                      std::size_t node_count) {
  if (from >= node_count || to >= node_count || from == to) {
    throw Error(std::string(graph) + ": edge " + std::to_string(edge) + " joins nodes " +
                std::to_string(from) + " and " + std::to_string(to) + " but the graph has " +
                std::to_string(node_count) + " nodes (and an edge needs two distinct ones)");
  }
}

std::optional<PoseGraphResult> solve_pose_graph(ceres::Problem& problem, ceres::Manifold& manifold,
                                                const std::vector<PoseGraphBlock>& blocks,
                                                const PoseGraphOptions& options) {
  bool any_free = false;
  for (const PoseGraphBlock& block : blocks) {
    if (!block.used) {
      continue;
    }
    problem.SetManifold(block.parameters, &manifold);
    if (block.fixed) {
      problem.SetParameterBlockConstant(block.parameters);
    } else {
      any_free = true;
    }
  }
  if (!any_free) {
    return std::nullopt;
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  PoseGraphResult result;
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  // summary.iterations[0] is the evaluation at the start point, not a step.
  result.iterations =
      summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
  return result;
}

}  // namespace stillslam
