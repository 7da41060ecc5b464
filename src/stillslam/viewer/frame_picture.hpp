#pragma once
// The frame view's picture: the colour frame with the dynamic mask tinted, the objects' boxes,
// kept keypoints green and rejected ones red (report/keypoint_overlay), scaled to the page's
// width and encoded as JPEG.
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/viewer/viewer_settings.hpp"

namespace stillslam {

[[nodiscard]] std::string frame_picture_jpeg(const cv::Mat& colour,
                                             const std::optional<KeypointRejection>& rejection,
                                             const ViewerSettings& settings);

}  // namespace stillslam
