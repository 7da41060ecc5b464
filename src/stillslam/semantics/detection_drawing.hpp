#pragma once
// Draws detections for people to look at: translucent masks, boxes, "class score" labels.
#include <opencv2/core.hpp>
#include <vector>

#include "stillslam/semantics/detection.hpp"

namespace stillslam {

// A copy of `bgr` with every detection drawn in its class's colour.
cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Detection>& detections);

}  // namespace stillslam
