#pragma once
// Closed-form alignment of an estimated trajectory's positions onto the ground truth's.
#include <Eigen/Core>
#include <string_view>

#include "stillslam/geometry/se3.hpp"

namespace stillslam {

enum class Alignment {
  se3,   // rigid (Horn 1987 / Umeyama 1991 without scale), what evaluate_ate.py does
  sim3,  // rigid plus one scale (Umeyama 1991), for monocular estimates of unknown scale
  none,  // the estimate is already in the ground truth's frame
};

// "se3", "sim3", "none"; anything else throws stillslam::Error naming the value.
Alignment parse_alignment(std::string_view name);
std::string_view alignment_name(Alignment alignment);

// The transform T minimising sum_i |data_i - T * model_i|^2 over the chosen group, where
// model = estimated positions and data = ground-truth positions (3 x n, same column order).
// Throws stillslam::Error for fewer than 2 columns (se3/sim3) or mismatched sizes, and for
// sim3 when the model points all coincide (no scale is defined).
Sim3 align_positions(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& data,
                     Alignment alignment);

}  // namespace stillslam
