#include "stillslam/features/feature_subset.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "stillslam/util/error.hpp"

namespace stillslam {

OrbFeatures select_features(const OrbFeatures& features, const std::vector<bool>& keep) {
  if (keep.size() != features.size()) {
    throw Error(
        fmt::format("select_features: {} flags for {} features", keep.size(), features.size()));
  }
  OrbFeatures kept;
  kept.pyramid = features.pyramid;
  kept.global_fast_threshold = features.global_fast_threshold;
  const auto count = static_cast<int>(std::count(keep.begin(), keep.end(), true));
  kept.keypoints.reserve(static_cast<std::size_t>(count));
  kept.undistorted.reserve(static_cast<std::size_t>(count));
  kept.descriptors.create(count, features.descriptors.cols, features.descriptors.type());
  std::vector<int> octaves;
  octaves.reserve(static_cast<std::size_t>(count));
  int row = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) {
      continue;
    }
    kept.keypoints.push_back(features.keypoints[i]);
    kept.undistorted.push_back(features.undistorted[i]);
    octaves.push_back(features.keypoints[i].octave);
    features.descriptors.row(static_cast<int>(i)).copyTo(kept.descriptors.row(row++));
  }
  kept.grid = FeatureGrid(features.grid.bounds(), kept.undistorted, octaves);
  return kept;
}

}  // namespace stillslam
