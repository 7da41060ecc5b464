#pragma once
// What the SE(3) and Sim(3) pose graphs share around their own parameter layouts and edge
// costs: the check of an edge's nodes, the gauge (fixed nodes) and the Levenberg-Marquardt solve.
#include <cstddef>
#include <optional>
#include <vector>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include "stillslam/optimize/pose_graph_optimizer.hpp"

namespace stillslam {

// Throws stillslam::Error naming the edge when it joins a missing node or a node to itself.
void check_edge_nodes(const char* graph, std::size_t edge, std::size_t from, std::size_t to,
                      std::size_t node_count);

struct PoseGraphBlock {
  double* parameters = nullptr;
  bool used = false;  // some edge joins it (Ceres knows only those)
  bool fixed = false;
};

// Puts every used block on `manifold`, holds the fixed ones, and solves; nothing (and nothing
// to copy back) when no used block is free.
std::optional<PoseGraphResult> solve_pose_graph(ceres::Problem& problem, ceres::Manifold& manifold,
                                                const std::vector<PoseGraphBlock>& blocks,
                                                const PoseGraphOptions& options);

}  // namespace stillslam
