#include "stillslam/features/feature_grid.hpp"

#include <algorithm>
#include <cmath>

namespace stillslam {

FeatureGrid::FeatureGrid(const ImageBounds& bounds, std::span<const cv::Point2f> points,
                         std::span<const int> octaves)
    : bounds_(bounds),
      cells_(static_cast<std::size_t>(kCols) * kRows),
      points_(points.begin(), points.end()),
      octaves_(octaves.begin(), octaves.end()) {
  CV_Assert(points.size() == octaves.size());
  const float width = bounds.max_x - bounds.min_x;
  const float height = bounds.max_y - bounds.min_y;
  if (!(width > 0.0F) || !(height > 0.0F)) {
    return;
  }
  cols_per_pixel_ = static_cast<float>(kCols) / width;
  rows_per_pixel_ = static_cast<float>(kRows) / height;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    // Compared as floats first: a point far outside (a corrupt map file's keypoint, say) would
    // not fit in an int.
    const float col = std::floor((points_[i].x - bounds.min_x) * cols_per_pixel_);
    const float row = std::floor((points_[i].y - bounds.min_y) * rows_per_pixel_);
    if (col >= 0.0F && col < static_cast<float>(kCols) && row >= 0.0F &&
        row < static_cast<float>(kRows)) {
      cells_[static_cast<std::size_t>(row) * kCols + static_cast<std::size_t>(col)].push_back(i);
    }
  }
}

std::span<const std::size_t> FeatureGrid::cell(int col, int row) const {
  if (cells_.empty() || col < 0 || col >= kCols || row < 0 || row >= kRows) {
    return {};
  }
  return cells_[static_cast<std::size_t>(row) * kCols + col];
}

std::vector<std::size_t> FeatureGrid::features_in_area(float x, float y, float radius,
                                                       int min_level, int max_level) const {
  std::vector<std::size_t> found;
  if (cells_.empty() || cols_per_pixel_ <= 0.0F || radius < 0.0F) {
    return found;
  }
  const int first_col =
      std::max(0, static_cast<int>(std::floor((x - radius - bounds_.min_x) * cols_per_pixel_)));
  const int last_col = std::min(
      kCols - 1, static_cast<int>(std::floor((x + radius - bounds_.min_x) * cols_per_pixel_)));
  const int first_row =
      std::max(0, static_cast<int>(std::floor((y - radius - bounds_.min_y) * rows_per_pixel_)));
  const int last_row = std::min(
      kRows - 1, static_cast<int>(std::floor((y + radius - bounds_.min_y) * rows_per_pixel_)));
  const float radius2 = radius * radius;
  for (int row = first_row; row <= last_row; ++row) {
    for (int col = first_col; col <= last_col; ++col) {
      for (const std::size_t index : cells_[static_cast<std::size_t>(row) * kCols + col]) {
        const int octave = octaves_[index];
        if ((min_level >= 0 && octave < min_level) || (max_level >= 0 && octave > max_level)) {
          continue;
        }
        const float dx = points_[index].x - x;
        const float dy = points_[index].y - y;
        if (dx * dx + dy * dy <= radius2) {
          found.push_back(index);
        }
      }
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace stillslam
