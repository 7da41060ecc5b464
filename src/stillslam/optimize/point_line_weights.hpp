#pragma once
// The weights lambda_p and lambda_l of the point and line terms of YPL-SLAM's cost (eq 9), from
// each image's score (eq 11) averaged over the images seen so far (eq 12):
//   r_r = N_l / N_p, beta = 1 / (e^-N_p + 1), s_r = mu S_d / S_0, M_p = beta r_r + s_r;
//   lambda_p = mean(M_p) if mean(r_r) <= r, else 1.25 mean(r_r); lambda_l = |1 - lambda_p|.
// N_p, N_l: matched points and lines of the image; S_d / S_0: its dynamic area fraction.
// Implemented as printed (LineWeightRule::paper). Note what it does: in a static scene
// (s_r = 0) with few lines, lambda_p = r_r is small and lambda_l = 1 - r_r large, and lambda_l
// vanishes when mean(M_p) = 1, then grows again beyond; the paper gives neither mu nor r.
// LineWeightRule::anchored (our default) keeps eq 11's score as the measure of how much the
// image needs its lines, but anchors the points: lambda_p = 1 and lambda_l = min(1, mean M_p).
// Points keep ORB-SLAM2's weighting, and lines weigh in as the view gets more dynamic or has
// more matched lines than points, never more than a point per residual.
#include <cstddef>

#include "stillslam/features/line_settings.hpp"

namespace stillslam {

struct PointLineWeights {
  double point = 1.0;  // lambda_p
  double line = 0.0;   // lambda_l
};

// One image's share of eq 11.
struct ImageMatchCounts {
  int matched_points = 0;         // N_p
  int matched_lines = 0;          // N_l
  double dynamic_fraction = 0.0;  // S_d / S_0, in [0, 1]
};

class PointLineWeighting {
 public:
  explicit PointLineWeighting(PointLineWeightSettings settings = {}) : settings_(settings) {}

  // Adds the image to the averages and returns the weights from the averages including it.
  PointLineWeights add(const ImageMatchCounts& image);
  // The weights from the averages so far (lambda_p = 1, lambda_l = 0 before any image).
  [[nodiscard]] PointLineWeights weights() const;
  [[nodiscard]] std::size_t images() const { return images_; }

 private:
  PointLineWeightSettings settings_;
  std::size_t images_ = 0;
  double score_sum_ = 0.0;  // sum of M_p
  double ratio_sum_ = 0.0;  // sum of r_r
};

}  // namespace stillslam
