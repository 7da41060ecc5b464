#pragma once
// The typical distance of a part of a depth image: what blur kernels and rendered blur take
// where a pixel has no depth of its own.
#include <optional>

#include <opencv2/core.hpp>

namespace stillslam {

// Median of the valid (finite, > 0) depths of CV_32F `depth_m` in `region`, sampling every
// other pixel; nullopt when it has none or `depth_m` is empty.
[[nodiscard]] std::optional<double> median_depth(const cv::Mat& depth_m, const cv::Rect& region);

}  // namespace stillslam
