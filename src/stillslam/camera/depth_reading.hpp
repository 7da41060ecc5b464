#pragma once
// What counts as a depth reading in a metric (CV_32F, metres) depth image: a positive, finite
// value. Zero, negative, NaN and infinite pixels are "no reading" (the System API's contract for
// metric depth).
#include <cmath>

namespace stillslam {

inline bool has_depth_reading(float metres) {
  return metres > 0.0F && std::isfinite(metres);
}

}  // namespace stillslam
