#include "stillslam/enhance/frame_enhancer.hpp"

#include "stillslam/enhance/learned_deblur.hpp"
#include "stillslam/enhance/motion_deblur.hpp"

namespace stillslam {

std::unique_ptr<FrameEnhancer> make_frame_enhancer(const PinholeCamera& camera,
                                                   const DeblurSettings& settings) {
  // A model is loaded only when it will be used: an unused Enhance.model path is not an error.
  if (settings.enabled && settings.method == DeblurMethod::onnx) {
    return std::make_unique<LearnedDeblurrer>(settings);
  }
  return std::make_unique<MotionDeblurrer>(camera, settings);
}

}  // namespace stillslam
