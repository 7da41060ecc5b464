#include "stillslam/optimize/pose_graph_optimizer.hpp"

#include <memory>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "stillslam/optimize/pose_graph_cost.hpp"
#include "stillslam/optimize/se3_jacobians.hpp"
#include "stillslam/optimize/se3_manifold.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

bool Se3EdgeCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const SE3 T_world_from = se3_from_parameters(parameters[0]);
  const SE3 T_world_to = se3_from_parameters(parameters[1]);
  const SE3 T_to_world = T_world_to.inverse();
  const Vector6d error = (T_to_from_measured_ * T_world_from.inverse() * T_world_to).log();
  Eigen::Map<Vector6d> residual(residuals);
  residual = sqrt_information_ * error;
  if (jacobians == nullptr) {
    return true;
  }
  const Matrix6d d_to =
      sqrt_information_ * se3_right_jacobian_inverse(error) * se3_adjoint(T_to_world);
  using LiftedJacobian = Eigen::Matrix<double, 6, kSe3AmbientSize, Eigen::RowMajor>;
  if (jacobians[0] != nullptr) {
    Eigen::Map<LiftedJacobian> j(jacobians[0]);
    j.leftCols<kSe3TangentSize>() = -d_to;
    j.col(kSe3TangentSize).setZero();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<LiftedJacobian> j(jacobians[1]);
    j.leftCols<kSe3TangentSize>() = d_to;
    j.col(kSe3TangentSize).setZero();
  }
  return true;
}

namespace {

// L^T of information = L L^T, or an Error naming the edge.
Matrix6d sqrt_information_transpose(const PoseGraphEdge& edge, std::size_t index) {
  const Matrix6d& information = edge.information;
  if (!information.allFinite() || !information.isApprox(information.transpose(), 1e-9)) {
    throw Error("pose graph: edge " + std::to_string(index) +
                " has an information matrix that is not symmetric");
  }
  const Eigen::LLT<Matrix6d> cholesky(information);
  if (cholesky.info() != Eigen::Success) {
    throw Error("pose graph: edge " + std::to_string(index) +
                " has an information matrix that is not positive definite");
  }
  return cholesky.matrixL().transpose();
}

}  // namespace

PoseGraphResult optimize_pose_graph(PoseGraphProblem& problem, const PoseGraphOptions& options) {
  std::vector<Se3Parameters> poses;
  poses.reserve(problem.nodes.size());
  for (const PoseGraphNode& node : problem.nodes) {
    poses.push_back(to_parameters(node.T_world_camera));
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  Se3Manifold manifold;
  std::vector<std::unique_ptr<Se3EdgeCost>> costs;
  std::vector<bool> node_used(poses.size(), false);
  for (std::size_t e = 0; e < problem.edges.size(); ++e) {
    const PoseGraphEdge& edge = problem.edges[e];
    if (edge.from >= poses.size() || edge.to >= poses.size() || edge.from == edge.to) {
      throw Error("pose graph: edge " + std::to_string(e) + " joins nodes " +
                  std::to_string(edge.from) + " and " + std::to_string(edge.to) +
                  " but the graph has " + std::to_string(poses.size()) +
                  " nodes (and an edge needs two distinct ones)");
    }
    costs.push_back(
        std::make_unique<Se3EdgeCost>(edge.T_from_to, sqrt_information_transpose(edge, e)));
    ceres_problem.AddResidualBlock(costs.back().get(), nullptr, poses[edge.from].data(),
                                   poses[edge.to].data());
    node_used[edge.from] = true;
    node_used[edge.to] = true;
  }
  PoseGraphResult result;
  bool any_free = false;
  for (std::size_t n = 0; n < poses.size(); ++n) {
    if (!node_used[n]) {
      continue;
    }
    ceres_problem.SetManifold(poses[n].data(), &manifold);
    if (problem.nodes[n].fixed) {
      ceres_problem.SetParameterBlockConstant(poses[n].data());
    } else {
      any_free = true;
    }
  }
  if (!any_free) {
    return result;
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  // summary.iterations[0] is the evaluation at the start point, not a step.
  result.iterations =
      summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;

  for (std::size_t n = 0; n < poses.size(); ++n) {
    if (!problem.nodes[n].fixed) {
      problem.nodes[n].T_world_camera = se3_from_parameters(poses[n].data());
    }
  }
  return result;
}

}  // namespace stillslam
