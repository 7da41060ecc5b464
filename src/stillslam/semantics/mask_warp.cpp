#include "stillslam/semantics/mask_warp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace stillslam {

Detection warp_detection(const Detection& detection, const cv::Matx33d& homography,
                         cv::Size image_size) {
  Detection warped = detection;
  const cv::Rect2f& box = detection.box;
  const std::array<cv::Point2f, 4> corners{{{box.x, box.y},
                                            {box.x + box.width, box.y},
                                            {box.x, box.y + box.height},
                                            {box.x + box.width, box.y + box.height}}};
  std::vector<cv::Point2f> moved;
  cv::perspectiveTransform(std::vector<cv::Point2f>(corners.begin(), corners.end()), moved,
                           cv::Matx33f(homography));
  float x0 = moved[0].x, x1 = moved[0].x, y0 = moved[0].y, y1 = moved[0].y;
  for (const cv::Point2f& corner : moved) {
    x0 = std::min(x0, corner.x);
    x1 = std::max(x1, corner.x);
    y0 = std::min(y0, corner.y);
    y1 = std::max(y1, corner.y);
  }
  // Clipped to the image: an object leaving the view keeps only its visible part.
  const auto width = static_cast<float>(image_size.width);
  const auto height = static_cast<float>(image_size.height);
  x0 = std::clamp(x0, 0.0F, width);
  x1 = std::clamp(x1, 0.0F, width);
  y0 = std::clamp(y0, 0.0F, height);
  y1 = std::clamp(y1, 0.0F, height);
  warped.box = cv::Rect2f(x0, y0, std::max(0.0F, x1 - x0), std::max(0.0F, y1 - y0));
  warped.mask_roi = pixel_rect(warped.box, image_size);
  warped.mask.release();
  if (!detection.has_mask() || warped.mask_roi.empty()) {
    return warped;
  }
  // Box-local source pixels to box-local target pixels: shift in, warp, shift out.
  const cv::Point source_origin = detection.mask_roi.tl();
  const cv::Point target_origin = warped.mask_roi.tl();
  const cv::Matx33d from_source_local(1, 0, source_origin.x, 0, 1, source_origin.y, 0, 0, 1);
  const cv::Matx33d to_target_local(1, 0, -target_origin.x, 0, 1, -target_origin.y, 0, 0, 1);
  const cv::Matx33d local = to_target_local * homography * from_source_local;
  // Nearest neighbour keeps the mask binary.
  cv::warpPerspective(detection.mask, warped.mask, local, warped.mask_roi.size(), cv::INTER_NEAREST,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  return warped;
}

std::optional<float> object_depth(const Detection& detection, const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1) {
    return std::nullopt;
  }
  const cv::Rect roi =
      detection.has_mask() ? detection.mask_roi : pixel_rect(detection.box, depth.size());
  const cv::Rect inside = roi & cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> readings;
  readings.reserve(static_cast<std::size_t>(inside.area()));
  for (int v = inside.y; v < inside.y + inside.height; ++v) {
    const float* row = depth.ptr<float>(v);
    const unsigned char* mask =
        detection.has_mask() ? detection.mask.ptr<unsigned char>(v - roi.y) : nullptr;
    for (int u = inside.x; u < inside.x + inside.width; ++u) {
      if ((mask == nullptr || mask[u - roi.x] != 0) && row[u] > 0.0F && std::isfinite(row[u])) {
        readings.push_back(row[u]);
      }
    }
  }
  if (readings.empty()) {
    return std::nullopt;
  }
  auto middle = readings.begin() + static_cast<std::ptrdiff_t>(readings.size() / 2);
  std::nth_element(readings.begin(), middle, readings.end());
  return *middle;
}

}  // namespace stillslam
