#pragma once
// Motion blur rendered into a real frame (issue 12, item 5: blurred benchmarks from real data):
// the frame as the camera would have seen it from each pose it passes through while the shutter
// is open, averaged. Each view is the frame warped by the flow its depth gives for that pose
// (pixels without depth take the frame's median depth); the flow is taken at the target pixel,
// which holds for the small motions of one exposure.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

// `colour`: CV_8UC3 (or CV_8UC1) of the camera's size; `depth_m`: CV_32F metres aligned with it
// (0 where unknown); `sample_from_frame`: for each instant of the exposure, the transform from
// the frame's camera to the camera at that instant. Returns the average of the views, of
// `colour`'s type.
[[nodiscard]] cv::Mat render_exposure_blur(const cv::Mat& colour, const cv::Mat& depth_m,
                                           const PinholeCamera& camera,
                                           const std::vector<SE3>& sample_from_frame);

}  // namespace stillslam
