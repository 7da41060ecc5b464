#pragma once
// SE(3) pose-graph optimisation for loop closing with RGB-D / stereo (scale is observable, so the
// essential graph of ORB-SLAM2's OptimizeEssentialGraph needs no Sim(3) there).
//
// Nodes hold T_world_camera (camera-to-world). An edge (i, j) measures T_i_j = T_wi^-1 T_wj and
// contributes r = log(T_ij_measured^-1 T_wi^-1 T_wj) weighted by its 6x6 information, in the
// tangent order [rho; phi] of SE3::exp. Solved by Levenberg-Marquardt on Ceres with the
// Se3Manifold (left perturbation T_wi <- exp(delta) T_wi) and closed-form Jacobians.
//
// Monocular loop closing solves the same graph over Sim(3): optimize/sim3_pose_graph.hpp.
#include <cstddef>
#include <vector>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct PoseGraphNode {
  SE3 T_world_camera;
  bool fixed = false;
};

struct PoseGraphEdge {
  std::size_t from = 0;  // i
  std::size_t to = 0;    // j
  SE3 T_from_to;         // measured T_i_j = T_wi^-1 T_wj
  // Symmetric positive definite; for a scalar weight w pass w * Matrix6d::Identity().
  Matrix6d information = Matrix6d::Identity();
};

struct PoseGraphProblem {
  std::vector<PoseGraphNode> nodes;
  std::vector<PoseGraphEdge> edges;
};

struct PoseGraphOptions {
  int max_iterations = 20;  // ORB-SLAM2's essential-graph optimisation runs 20 LM iterations
  int num_threads = 1;      // 1 keeps results reproducible
};

struct PoseGraphResult {
  double initial_cost = 0.0;  // 1/2 sum r^T Omega r
  double final_cost = 0.0;
  int iterations = 0;
};

// Optimises the free nodes in place. Throws stillslam::Error for an edge naming a missing node or
// an information matrix that is not symmetric positive definite.
PoseGraphResult optimize_pose_graph(PoseGraphProblem& problem,
                                    const PoseGraphOptions& options = {});

}  // namespace stillslam
