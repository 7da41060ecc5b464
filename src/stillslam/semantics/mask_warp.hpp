#pragma once
// A detection moved to another view of its object by an image homography: the box becomes the
// bounding box of its warped corners, the instance mask is resampled into the new box. Used to
// carry a frame's detections to a later frame (see dynamics/carried_detections.hpp).
#include <optional>

#include <opencv2/core.hpp>

#include "stillslam/semantics/detection.hpp"

namespace stillslam {

// `homography` maps pixels of the detection's frame to the other frame. The warped mask stays
// box-local over pixel_rect(box, image_size); a detection warped wholly outside the image
// comes back with an empty box.
[[nodiscard]] Detection warp_detection(const Detection& detection, const cv::Matx33d& homography,
                                       cv::Size image_size);

// The object's depth in `depth` (CV_32F metres, 0 = no reading): the median of the readings
// under its mask (under its box without one); nullopt without readings.
[[nodiscard]] std::optional<float> object_depth(const Detection& detection, const cv::Mat& depth);

}  // namespace stillslam
