#pragma once
// The frame view's picture: the colour frame with the dynamic mask tinted, the objects' boxes,
// kept keypoints green and rejected ones red (report/keypoint_overlay), scaled to the page's
// width and encoded as JPEG. report.html's thumbnails are the same pictures.
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stillslam/interface/rgbd_tracker.hpp"

namespace stillslam {

// The drawn frame, scaled down to `max_width` pixels when wider.
[[nodiscard]] cv::Mat frame_picture(const cv::Mat& colour,
                                    const std::optional<KeypointRejection>& rejection,
                                    int max_width);

// `picture` as JPEG bytes at `quality` (1..100).
[[nodiscard]] std::string jpeg_bytes(const cv::Mat& picture, int quality);

}  // namespace stillslam
