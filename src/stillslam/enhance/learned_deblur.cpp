#include "stillslam/enhance/learned_deblur.hpp"

#include <stdexcept>

namespace stillslam {

LearnedDeblurrer::LearnedDeblurrer(const DeblurSettings& settings)
    : settings_(settings), model_(settings.learned) {}

DeblurOutcome LearnedDeblurrer::enhance(const cv::Mat& image, const cv::Mat& /*depth_m*/,
                                        const std::optional<Vector6d>& /*velocity*/) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1) {
    throw std::invalid_argument("LearnedDeblurrer: the image must be 8-bit BGR or grey");
  }
  DeblurOutcome outcome;
  outcome.image = image;
  outcome.blur = measure_blur(image, settings_.blur_measure);
  if (!settings_.enabled || image.channels() != 3 ||
      outcome.blur.value() < settings_.blur_threshold) {
    return outcome;
  }
  outcome.image = model_.apply(image);
  outcome.enhanced = true;
  return outcome;
}

}  // namespace stillslam
