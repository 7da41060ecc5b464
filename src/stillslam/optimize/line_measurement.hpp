#pragma once
// What one segment measured of one 3-D line (the observation of eq 8), kept apart from the Ceres
// cost so that problem descriptions (bundle_adjuster.hpp) need no Ceres headers.
#include <Eigen/Core>

namespace stillslam {

struct LineMeasurement {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // undistorted pixels
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double inv_sigma2 = 1.0;  // 1 / sigma^2 of each endpoint distance (pixels^-2)
  double weight = 1.0;      // lambda_l of eq 9 (see point_line_weights.hpp)
};

}  // namespace stillslam
