#pragma once
// The scale pyramid of the ORB extractor: per-level scale factors, sigma² (the variance of a
// keypoint's position measured at that level, used to weight reprojection errors), and the
// per-level feature quota that ORB-SLAM distributes as a geometric series over the levels.
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

class ScalePyramid {
 public:
  ScalePyramid() : ScalePyramid(8, 1.2, 1000) {}
  // Throws stillslam::Error for n_levels < 1, scale_factor <= 1 (with more than one level) or
  // n_features < 0.
  ScalePyramid(int n_levels, double scale_factor, int n_features);

  [[nodiscard]] int levels() const { return static_cast<int>(scale_.size()); }
  [[nodiscard]] double scale_factor() const { return scale_factor_; }
  [[nodiscard]] double log_scale_factor() const { return log_scale_factor_; }
  // scale_factor^level: level-0 pixels per level pixel.
  [[nodiscard]] double scale(int level) const { return scale_.at(level); }
  [[nodiscard]] double inverse_scale(int level) const { return 1.0 / scale_.at(level); }
  [[nodiscard]] double sigma2(int level) const { return sigma2_.at(level); }
  [[nodiscard]] double inverse_sigma2(int level) const { return 1.0 / sigma2_.at(level); }
  [[nodiscard]] const std::vector<double>& scales() const { return scale_; }
  [[nodiscard]] const std::vector<double>& sigma2s() const { return sigma2_; }
  // How many features each level keeps; sums to n_features.
  [[nodiscard]] const std::vector<int>& feature_quota() const { return quota_; }

  // Level images: level 0 is `grey` itself (shared, not copied); level l is level l-1 resized
  // bilinearly to round(size / scale(l)). One 1.2x bilinear step barely aliases and costs a
  // fraction of resampling every level from level 0 with pixel-area averaging.
  [[nodiscard]] std::vector<cv::Mat> build(const cv::Mat& grey) const;
  [[nodiscard]] cv::Size level_size(cv::Size level0, int level) const;

 private:
  double scale_factor_ = 1.2;
  double log_scale_factor_ = 0.0;
  std::vector<double> scale_;
  std::vector<double> sigma2_;
  std::vector<int> quota_;
};

}  // namespace stillslam
