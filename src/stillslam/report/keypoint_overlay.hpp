#pragma once
// A picture of what dynamic-feature rejection did with one frame: kept keypoints green,
// rejected ones red, and the outline of the ground-truth moving objects when there are any.
#include <opencv2/core.hpp>

#include "stillslam/interface/rgbd_tracker.hpp"

namespace stillslam {

[[nodiscard]] cv::Mat draw_keypoint_rejection(const cv::Mat& colour,
                                              const KeypointRejection& rejection,
                                              const cv::Mat& ground_truth_mask = {});

// Tints the dynamic mask red and outlines the detected objects' boxes in `picture` (the colour
// frame the rejection came from), under the keypoints draw_keypoint_rejection adds.
void draw_dynamic_objects(cv::Mat& picture, const KeypointRejection& rejection);

}  // namespace stillslam
