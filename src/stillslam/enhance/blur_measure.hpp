#pragma once
// How blurred a frame is, from the image alone: the "blur effect" of Crete-Roffet, Dolmiere,
// Ladret and Nicolas (SPIE 2007). The image is blurred again with a strong low-pass filter; a
// sharp image loses much of its neighbour-to-neighbour variation, an already blurred one
// little. The measure is the fraction of variation that survives, 0 (sharp) to 1 (no detail
// to lose), per direction: it does not depend on the image's contrast or brightness, and needs
// no reference, so one threshold serves every camera.
#include <opencv2/core.hpp>

#include "stillslam/enhance/enhance_settings.hpp"

namespace stillslam {

struct BlurMeasure {
  double horizontal = 0.0;  // blur along rows (a horizontal pan)
  double vertical = 0.0;    // blur along columns (a tilt)
  // The paper's overall measure: the worse direction.
  [[nodiscard]] double value() const { return horizontal > vertical ? horizontal : vertical; }
};

// `image`: CV_8U grey or CV_8UC3 BGR. Throws std::invalid_argument for other types or an
// image smaller than the low-pass filter.
[[nodiscard]] BlurMeasure measure_blur(const cv::Mat& image,
                                       const BlurMeasureSettings& settings = {});

}  // namespace stillslam
