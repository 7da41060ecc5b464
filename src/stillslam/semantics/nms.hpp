#pragma once
// Per-class non-maximum suppression of decoded candidates.
#include <opencv2/core.hpp>
#include <vector>

namespace stillslam {

// One decoded box before suppression, in network-input pixels.
struct Candidate {
  int class_id = -1;
  float score = 0.0f;
  cv::Rect2f box;
  std::vector<float> mask_coefficients;  // YOLO-seg heads only
};

// Keeps, class by class, the highest-scoring candidates whose IoU with every kept box of the
// same class is at most `iou_threshold` (cv::dnn::NMSBoxes); boxes of different classes never
// suppress each other. The result is sorted by score, highest first, and cut to
// `max_detections` (no cut when it is 0 or less).
std::vector<Candidate> suppress_non_maxima(std::vector<Candidate> candidates, float iou_threshold,
                                           int max_detections);

}  // namespace stillslam
