#pragma once
// One detected object in image pixels, the common currency of every detector backend.
#include <opencv2/core.hpp>
#include <string>

namespace stillslam {

struct Detection {
  int class_id = -1;       // index into the model's class list (COCO-80 for most models)
  std::string class_name;  // as the model's names file spells it ("person", "tvmonitor", ...)
  float score = 0.0f;      // the backend's final confidence in [0, 1]
  cv::Rect2f box;          // x, y, width, height in pixels of the image given to detect()

  // Instance mask, box-local: CV_8U, 255 = object, 0 = background, of size mask_roi.size();
  // mask_roi is pixel_rect(box, image size), so mask(v - mask_roi.y, u - mask_roi.x) answers
  // pixel (u, v). Empty for box-only models. Box-local keeps a frame's masks small (a
  // full-image mask per object would cost 300 kB each at 640x480).
  cv::Mat mask;
  cv::Rect mask_roi;

  [[nodiscard]] bool has_mask() const { return !mask.empty(); }
};

// The integer pixels a box touches (floor of the top-left, ceil of the bottom-right), clipped
// to the image; empty when the box lies outside it.
cv::Rect pixel_rect(const cv::Rect2f& box, cv::Size image_size);

// Intersection over union of two boxes; 0 when either is empty.
float intersection_over_union(const cv::Rect2f& a, const cv::Rect2f& b);

// Pixels of the object: the mask's non-zero pixels, or the box area (rounded) without a mask.
int mask_area(const Detection& detection);

// Whether image point (u, v) belongs to the object: inside the mask when there is one,
// inside the box otherwise.
bool covers(const Detection& detection, cv::Point2f point);

}  // namespace stillslam
