#include "stillslam/tracking/frame_bow.hpp"

namespace stillslam {

void compute_bow(const Vocabulary& vocabulary, Frame& frame) {
  auto& observations = frame.observations();
  if (!observations.bow.empty() || frame.size() == 0) {
    return;
  }
  BowTransform transform =
      vocabulary.transform(observations.features.descriptors, Vocabulary::kDefaultLevelsUp);
  observations.bow = std::move(transform.bow);
  observations.feature_vector = std::move(transform.features);
}

}  // namespace stillslam
