#pragma once
// Sim(3) pose-graph optimisation: monocular loop closing, where the scale drifts along the
// trajectory and a loop must correct it (Strasdat et al., RSS 2010, sec. IV; ORB-SLAM sec. VI-D:
// the essential graph optimised over 7-dof similarities).
//
// The same graph as optimize_pose_graph (pose_graph_optimizer.hpp), with similarities: nodes
// hold S_world_camera, an edge (i, j) measures S_i_j = S_wi^-1 S_wj and contributes
// r = e(S_ij^-1 S_wi^-1 S_wj) with e the 7-vector of Sim3Of::error_vector, weighted by a scalar
// (ORB-SLAM weighs every essential-graph edge the same). Solved by Levenberg-Marquardt on Ceres
// with automatic derivatives on the Sim3Manifold.
#include <cstddef>
#include <vector>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/optimize/pose_graph_optimizer.hpp"

namespace stillslam {

struct Sim3PoseGraphNode {
  Sim3 S_world_camera;
  bool fixed = false;
};

struct Sim3PoseGraphEdge {
  std::size_t from = 0;  // i
  std::size_t to = 0;    // j
  Sim3 S_from_to;        // measured S_i_j = S_wi^-1 S_wj
  double weight = 1.0;   // the residual is scaled by sqrt(weight)
};

struct Sim3PoseGraphProblem {
  std::vector<Sim3PoseGraphNode> nodes;
  std::vector<Sim3PoseGraphEdge> edges;
};

// Optimises the free nodes in place. Throws stillslam::Error for an edge naming a missing node
// or a weight that is not positive.
PoseGraphResult optimize_sim3_pose_graph(Sim3PoseGraphProblem& problem,
                                         const PoseGraphOptions& options = {});

}  // namespace stillslam
