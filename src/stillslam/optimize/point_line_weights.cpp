#include "stillslam/optimize/point_line_weights.hpp"

#include <algorithm>
#include <cmath>

namespace stillslam {

PointLineWeights PointLineWeighting::add(const ImageMatchCounts& image) {
  // Eq 11. With no matched point r_r is unbounded; one point stands in, so an image tracked by
  // lines alone counts with a ratio of N_l.
  const double points = std::max(1, image.matched_points);
  const double ratio = static_cast<double>(image.matched_lines) / points;
  const double beta = 1.0 / (std::exp(-static_cast<double>(image.matched_points)) + 1.0);
  const double dynamic_score = settings_.mu * std::clamp(image.dynamic_fraction, 0.0, 1.0);
  score_sum_ += beta * ratio + dynamic_score;
  ratio_sum_ += ratio;
  ++images_;
  return weights();
}

PointLineWeights PointLineWeighting::weights() const {
  if (images_ == 0) {
    return {};
  }
  // Eq 12.
  const double count = static_cast<double>(images_);
  const double mean_score = score_sum_ / count;
  const double mean_ratio = ratio_sum_ / count;
  PointLineWeights weights;
  if (settings_.rule == LineWeightRule::anchored) {
    weights.point = 1.0;
    weights.line = std::min(1.0, mean_score);
    return weights;
  }
  weights.point = mean_ratio <= settings_.ratio_limit ? mean_score : 1.25 * mean_ratio;
  weights.line = std::abs(1.0 - weights.point);
  return weights;
}

}  // namespace stillslam
