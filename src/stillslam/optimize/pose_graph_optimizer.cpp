#include "stillslam/optimize/pose_graph_optimizer.hpp"

#include <memory>
#include <optional>
#include <string>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>

#include "stillslam/optimize/pose_graph_cost.hpp"
#include "stillslam/optimize/pose_graph_solve.hpp"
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
    check_edge_nodes("pose graph", e, edge.from, edge.to, poses.size());
    costs.push_back(
        std::make_unique<Se3EdgeCost>(edge.T_from_to, sqrt_information_transpose(edge, e)));
    ceres_problem.AddResidualBlock(costs.back().get(), nullptr, poses[edge.from].data(),
                                   poses[edge.to].data());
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
    if (!problem.nodes[n].fixed) {
      problem.nodes[n].T_world_camera = se3_from_parameters(poses[n].data());
    }
  }
  return *result;
}

}  // namespace stillslam
