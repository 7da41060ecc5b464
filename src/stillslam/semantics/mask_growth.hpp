#pragma once
// A depth-layer mask grown past its detection's box. A detector's box misses what it did not
// see as the person: an arm held out, the head of someone close to the camera, the part of a
// person cut by the image border or half hidden behind another. The rest of the body is the
// same surface, so it continues the layer in depth: from the mask's pixels on the box edge the
// mask spreads through neighbouring pixels whose depths change by less than a small share of
// the depth (a depth discontinuity ends the object) and stay inside the layer's depth band.
// It does not spread below the box, nor sideways in its floor rows, where the feet stand on a
// floor that also continues them in depth (unless the image bottom cuts the box: no feet).
#include <cmath>

#include <opencv2/core.hpp>

#include "stillslam/semantics/detection.hpp"

namespace stillslam {

struct MaskGrowthSettings {
  // How far past its box a mask may grow, as a share of the box's width on either side and of
  // its height above it; 0 (the default) disables the growth. Not on by default: with 0.25
  // (and the surface test and the missed-detection hold) the dynaug hard-people composites
  // gained recall but lost more precision (close seed 0: recall / precision 0.858 / 0.852 ->
  // 0.904 / 0.815; border seed 0: 0.921 / 0.751 -> 0.929 / 0.676; see README).
  double max_share = 0.0;
  // Depth band of the layer the grown pixels must stay in, around the mask's own depths: a
  // table or a counter the person touches continues them in depth too, but runs on past them.
  double band_margin_m = 0.1;
};

// Whether depth `to` continues the surface at depth `from` (both read, metres).
[[nodiscard]] inline bool same_surface(float from, float to, double step_relative) {
  return std::abs(to - from) <= step_relative * from;
}

// Grows `detection`'s mask (box-local over pixel_rect(box), see Detection) past the box over
// `depth` (CV_32F metres, 0 = no reading, the image's size), one surface by `step_relative`,
// not sideways in the lowest `floor_rows_fraction` of the box. The box becomes the bounding
// box of the box and the grown mask, mask_roi with it. A detection without a mask is left as
// it is.
void grow_mask_past_box(Detection& detection, const cv::Mat& depth,
                        const MaskGrowthSettings& settings, double step_relative,
                        double floor_rows_fraction);

}  // namespace stillslam
