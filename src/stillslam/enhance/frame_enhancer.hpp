#pragma once
// The enhancement stage between the reader and feature extraction (issue 12): a frame in, the
// frame the detector and the feature extractor see out, with its blur measure. Two kinds: the
// motion deblurrer (the camera's predicted motion, no weights) and the learned one (an ONNX
// image-to-image model the user has); Enhance.method picks.
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/enhance/blur_measure.hpp"
#include "stillslam/enhance/enhance_settings.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct DeblurOutcome {
  cv::Mat image;  // the deblurred frame, or the input itself (not copied) when left alone
  BlurMeasure blur;
  bool enhanced = false;
  double longest_kernel_px = 0.0;  // of the tiles' predicted kernels (0 without a velocity)
};

class FrameEnhancer {
 public:
  virtual ~FrameEnhancer() = default;

  // `image`: CV_8UC3 BGR or CV_8U grey of the camera's size; `depth_m`: CV_32F metres aligned
  // with it (<= 0 or non-finite where unknown), or empty; `velocity`: the camera's predicted
  // motion per second (see motion_blur_kernel), nullopt before the tracker has one. With
  // Enhance.enabled off the frame is only measured.
  [[nodiscard]] virtual DeblurOutcome enhance(const cv::Mat& image, const cv::Mat& depth_m,
                                              const std::optional<Vector6d>& velocity) = 0;
};

// The enhancer settings.method names; an Error when its model cannot be loaded.
[[nodiscard]] std::unique_ptr<FrameEnhancer> make_frame_enhancer(const PinholeCamera& camera,
                                                                 const DeblurSettings& settings);

}  // namespace stillslam
