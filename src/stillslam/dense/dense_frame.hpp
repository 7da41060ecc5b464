#pragma once
// One keyframe as the dense map takes it: colour, depth in the colour camera with every pixel
// that must not enter the map set to 0 (moving objects, beyond the depth range), and its pose.
#include <opencv2/core.hpp>

#include "stillslam/dense/dense_settings.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct DenseFrame {
  cv::Mat colour;  // CV_8UC3, BGR
  cv::Mat depth;   // CV_32FC1, metres, 0 = left out
  SE3 camera_to_world;
};

// `depth` (CV_32FC1 metres, in the colour camera's grid) without the pixels of `dynamic_mask`
// (CV_8UC1, non-zero = moving; may be empty) grown by settings.mask_dilation_px, and without
// depth beyond settings.max_depth. Returns a new image; `depth` is not written.
[[nodiscard]] cv::Mat static_depth(const cv::Mat& depth, const cv::Mat& dynamic_mask,
                                   const DenseSettings& settings);

}  // namespace stillslam
