#pragma once
// Deblurring by a learned image-to-image model (issue 12, item 3; the enhanced-YOLOv7 paper runs
// DeblurGAN-v2 on every frame): the same policy as the motion deblurrer — only frames whose blur
// measure reaches Enhance.blurThreshold are touched — and the model on colour frames.
#include "stillslam/enhance/frame_enhancer.hpp"
#include "stillslam/enhance/onnx_image_model.hpp"

namespace stillslam {

class LearnedDeblurrer final : public FrameEnhancer {
 public:
  // Loads settings.learned.model (an Error names the file when it cannot).
  explicit LearnedDeblurrer(const DeblurSettings& settings);

  // The camera's motion is not needed: the model sees the blur in the image itself. Grey frames
  // are only measured (the model takes three channels).
  [[nodiscard]] DeblurOutcome enhance(const cv::Mat& image, const cv::Mat& depth_m,
                                      const std::optional<Vector6d>& velocity) override;

 private:
  DeblurSettings settings_;
  OnnxImageModel model_;
};

}  // namespace stillslam
