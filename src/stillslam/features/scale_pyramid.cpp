#include "stillslam/features/scale_pyramid.hpp"

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {

ScalePyramid::ScalePyramid(int n_levels, double scale_factor, int n_features)
    : scale_factor_(scale_factor) {
  if (n_levels < 1) {
    throw Error("ORBextractor.nLevels must be at least 1, got " + std::to_string(n_levels));
  }
  if (n_levels > 1 && !(scale_factor > 1.0)) {
    throw Error("ORBextractor.scaleFactor must be greater than 1, got " +
                std::to_string(scale_factor));
  }
  if (n_features < 0) {
    throw Error("ORBextractor.nFeatures must not be negative, got " + std::to_string(n_features));
  }
  log_scale_factor_ = std::log(scale_factor);
  scale_.resize(n_levels);
  sigma2_.resize(n_levels);
  for (int level = 0; level < n_levels; ++level) {
    scale_[level] = std::pow(scale_factor, level);
    sigma2_[level] = scale_[level] * scale_[level];
  }

  // Level l has 1/s² the area of level l-1; ORB-SLAM gives it 1/s of the features (a geometric
  // series with ratio 1/s summing to n_features), the last level taking what rounding left over.
  quota_.assign(n_levels, 0);
  const double ratio = 1.0 / scale_factor;
  const double first =
      n_levels == 1 ? n_features : n_features * (1.0 - ratio) / (1.0 - std::pow(ratio, n_levels));
  int assigned = 0;
  double per_level = first;
  for (int level = 0; level + 1 < n_levels; ++level) {
    quota_[level] = static_cast<int>(std::lround(per_level));
    assigned += quota_[level];
    per_level *= ratio;
  }
  quota_[n_levels - 1] = std::max(n_features - assigned, 0);
}

cv::Size ScalePyramid::level_size(cv::Size level0, int level) const {
  const double inverse = inverse_scale(level);
  return {static_cast<int>(std::lround(level0.width * inverse)),
          static_cast<int>(std::lround(level0.height * inverse))};
}

std::vector<cv::Mat> ScalePyramid::build(const cv::Mat& grey) const {
  std::vector<cv::Mat> images(levels());
  images[0] = grey;
  for (int level = 1; level < levels(); ++level) {
    cv::resize(images[level - 1], images[level], level_size(grey.size(), level), 0.0, 0.0,
               cv::INTER_LINEAR);
  }
  return images;
}

}  // namespace stillslam
