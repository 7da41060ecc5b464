#pragma once
// Keeping part of a frame's features: dynamic-feature rejection drops the keypoints that lie on
// moving objects before tracking sees the frame, so nothing downstream (tracking, mapping,
// relocalisation, loop detection) can use them.
#include <vector>

#include "stillslam/features/orb_extractor.hpp"

namespace stillslam {

// The features i with keep[i] (keep.size() == features.size(), else stillslam::Error), in their
// original order, with the grid rebuilt over the same image bounds.
[[nodiscard]] OrbFeatures select_features(const OrbFeatures& features,
                                          const std::vector<bool>& keep);

}  // namespace stillslam
