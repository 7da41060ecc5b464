#pragma once
// Deblurring by the camera's own motion (issue 12, item 2), the stage between the reader and
// feature extraction: the frame's blur is measured (blur_measure), and only a frame that is
// blurred while the camera is predicted to move gets each tile's motion kernel
// (motion_blur_kernel, from the tile's median depth) and Wiener deconvolution of its luminance
// (wiener_deconvolution). Tiles overlap and are blended with tent weights, so neighbouring
// kernels meet without seams; a tile whose kernel is too short keeps its pixels.
#include "stillslam/enhance/frame_enhancer.hpp"

namespace stillslam {

class MotionDeblurrer final : public FrameEnhancer {
 public:
  MotionDeblurrer(const PinholeCamera& camera, const DeblurSettings& settings);

  [[nodiscard]] DeblurOutcome enhance(const cv::Mat& image, const cv::Mat& depth_m,
                                      const std::optional<Vector6d>& velocity) override;

 private:
  PinholeCamera camera_;
  DeblurSettings settings_;
};

}  // namespace stillslam
