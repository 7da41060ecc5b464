#pragma once
// A keyframe's dynamic mask grown over the rest of the person it covers, for the dense map only
// (tracking keeps its own mask). The masks tracking draws stop short of people: a depth layer
// cut by the detector's box loses the arm or the foot outside the box, a box misses the rim, a
// mask of the previous detection lags a fast limb. In a depth image a person is one surface,
// continuous from pixel to pixel and separated from what is behind by a jump, so the mask is
// grown, breadth first, across neighbours whose depth is continuous with it (region growing
// on depth, as in the depth-layer masks of DynaSLAM-style pipelines, here seeded by the mask).
// Kept from the still scene by: a bounded number of steps (a person touching the floor or a
// wall passes growth on to it, within radius_px), and a depth band around each mask region's
// reference depth (the 30th percentile of its readings: the person is the near part of a box),
// which both the seeds and the grown pixels must lie in (a box also covers the wall behind the
// person; it must not seed growth).
#include <opencv2/core.hpp>

#include "stillslam/dense/dense_settings.hpp"

namespace stillslam {

// `mask`: CV_8UC1, non-zero = moving (may be empty); `depth`: CV_32FC1, metres, 0 = none, same
// size. Returns the grown mask (255 = moving), a new image; `mask` itself when settings are
// off or it is empty.
[[nodiscard]] cv::Mat spread_mask(const cv::Mat& mask, const cv::Mat& depth,
                                  const MaskSpreadSettings& settings);

}  // namespace stillslam
