#include "stillslam/dense/dense_frame.hpp"

#include <opencv2/imgproc.hpp>

namespace stillslam {

cv::Mat static_depth(const cv::Mat& depth, const cv::Mat& dynamic_mask,
                     const DenseSettings& settings) {
  cv::Mat kept = depth.clone();
  kept.setTo(0.0F, depth > settings.max_depth);
  if (dynamic_mask.empty() || cv::countNonZero(dynamic_mask) == 0) {
    return kept;
  }
  cv::Mat removed;  // never `dynamic_mask` itself when grown: dilate would write the caller's
  if (settings.mask_dilation_px <= 0) {
    removed = dynamic_mask;
  } else {
    const int diameter = 2 * settings.mask_dilation_px + 1;
    cv::dilate(dynamic_mask, removed,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {diameter, diameter}));
  }
  kept.setTo(0.0F, removed);
  return kept;
}

}  // namespace stillslam
