#include "stillslam/enhance/median_depth.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stillslam {

std::optional<double> median_depth(const cv::Mat& depth_m, const cv::Rect& region) {
  if (depth_m.empty()) {
    return std::nullopt;
  }
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(region.area()) / 4);
  for (int y = region.y; y < region.y + region.height; y += 2) {  // every other pixel: enough
    const float* row = depth_m.ptr<float>(y);
    for (int x = region.x; x < region.x + region.width; x += 2) {
      if (std::isfinite(row[x]) && row[x] > 0.0F) {
        values.push_back(row[x]);
      }
    }
  }
  if (values.empty()) {
    return std::nullopt;
  }
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace stillslam
