#pragma once
// Deblurring by the camera's own motion (issue 12, item 2), the stage between the reader and
// feature extraction: the frame's blur is measured (blur_measure), and only a frame that is
// blurred while the camera is predicted to move gets each tile's motion kernel
// (motion_blur_kernel, from the tile's median depth) and Wiener deconvolution of its luminance
// (wiener_deconvolution). Tiles overlap and are blended with tent weights, so neighbouring
// kernels meet without seams; a tile whose kernel is too short keeps its pixels.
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

class MotionDeblurrer {
 public:
  MotionDeblurrer(const PinholeCamera& camera, const DeblurSettings& settings);

  // `image`: CV_8UC3 BGR or CV_8U grey of the camera's size; `depth_m`: CV_32F metres aligned
  // with it (<= 0 or non-finite where unknown), or empty; `velocity`: the camera's predicted
  // motion per second (see motion_blur_kernel), nullopt before the tracker has one. With
  // settings.enabled off the frame is only measured.
  [[nodiscard]] DeblurOutcome enhance(const cv::Mat& image, const cv::Mat& depth_m,
                                      const std::optional<Vector6d>& velocity) const;

 private:
  PinholeCamera camera_;
  DeblurSettings settings_;
};

}  // namespace stillslam
