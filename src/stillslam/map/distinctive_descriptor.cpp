#include "stillslam/map/distinctive_descriptor.hpp"

#include <algorithm>
#include <limits>

#include "stillslam/features/orb_matcher.hpp"

namespace stillslam {

cv::Mat distinctive_descriptor(const std::vector<const std::uint8_t*>& descriptors) {
  if (descriptors.empty()) {
    return {};
  }
  const std::size_t n = descriptors.size();
  std::vector<int> distances(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int d = hamming_distance(descriptors[i], descriptors[j]);
      distances[i * n + j] = d;
      distances[j * n + i] = d;
    }
  }
  std::size_t best = 0;
  int best_median = std::numeric_limits<int>::max();
  std::vector<int> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(distances.begin() + static_cast<long>(i * n), n, row.begin());
    std::nth_element(row.begin(), row.begin() + static_cast<long>((n - 1) / 2), row.end());
    const int median = row[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  cv::Mat descriptor(1, 32, CV_8U);
  std::copy_n(descriptors[best], 32, descriptor.ptr<std::uint8_t>());
  return descriptor;
}

}  // namespace stillslam
