#include "stillslam/semantics/detection.hpp"

#include <algorithm>
#include <cmath>

namespace stillslam {

cv::Rect pixel_rect(const cv::Rect2f& box, cv::Size image_size) {
  const int x0 = std::max(0, static_cast<int>(std::floor(box.x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(box.y)));
  const int x1 = std::min(image_size.width, static_cast<int>(std::ceil(box.x + box.width)));
  const int y1 = std::min(image_size.height, static_cast<int>(std::ceil(box.y + box.height)));
  if (x1 <= x0 || y1 <= y0) {
    return {};
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

float intersection_over_union(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float intersection = (a & b).area();
  const float union_area = a.area() + b.area() - intersection;
  return union_area > 0.0f ? intersection / union_area : 0.0f;
}

int mask_area(const Detection& detection) {
  if (detection.has_mask()) {
    return cv::countNonZero(detection.mask);
  }
  return static_cast<int>(std::lround(detection.box.area()));
}

bool covers(const Detection& detection, cv::Point2f point) {
  if (!detection.has_mask()) {
    return detection.box.contains(point);
  }
  const cv::Point pixel(static_cast<int>(std::floor(point.x)) - detection.mask_roi.x,
                        static_cast<int>(std::floor(point.y)) - detection.mask_roi.y);
  if (pixel.x < 0 || pixel.y < 0 || pixel.x >= detection.mask.cols ||
      pixel.y >= detection.mask.rows) {
    return false;
  }
  return detection.mask.at<unsigned char>(pixel) != 0;
}

}  // namespace stillslam
