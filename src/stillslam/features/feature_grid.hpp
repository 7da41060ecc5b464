#pragma once
// A 64 x 48 bucket grid over the undistorted image bounds (ORB-SLAM's frame grid), so the features
// near a predicted pixel are found without scanning all of them (projection matching).
#include <cstddef>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

// The undistorted image's extent: with lens distortion the image corners move, so the grid spans
// their undistorted positions instead of [0, width] x [0, height].
struct ImageBounds {
  float min_x = 0.0F;
  float max_x = 0.0F;
  float min_y = 0.0F;
  float max_y = 0.0F;
};

class FeatureGrid {
 public:
  static constexpr int kCols = 64;
  static constexpr int kRows = 48;

  FeatureGrid() = default;
  // `points[i]` (undistorted pixels) and `octaves[i]` describe feature i; points outside the
  // bounds are not indexed (they can still be matched by brute force).
  FeatureGrid(const ImageBounds& bounds, std::span<const cv::Point2f> points,
              std::span<const int> octaves);

  [[nodiscard]] const ImageBounds& bounds() const { return bounds_; }
  // Indices of the features within `radius` pixels (Euclidean) of (x, y) whose octave lies in
  // [min_level, max_level]; a negative bound is no bound. Sorted ascending.
  [[nodiscard]] std::vector<std::size_t> features_in_area(float x, float y, float radius,
                                                          int min_level = -1,
                                                          int max_level = -1) const;
  // The features bucketed in one cell (col in [0, kCols), row in [0, kRows)).
  [[nodiscard]] std::span<const std::size_t> cell(int col, int row) const;

 private:
  ImageBounds bounds_;
  float cols_per_pixel_ = 0.0F;
  float rows_per_pixel_ = 0.0F;
  std::vector<std::vector<std::size_t>> cells_;
  std::vector<cv::Point2f> points_;
  std::vector<int> octaves_;
};

}  // namespace stillslam
