#include "stillslam/map/landmark.hpp"

#include "stillslam/map/distinctive_descriptor.hpp"
#include "stillslam/map/keyframe.hpp"

namespace stillslam {

Landmark::Landmark(std::uint64_t id, KeyFrame* reference, std::uint64_t created_in_frame)
    : id_(id),
      reference_(reference),
      first_keyframe_id_(reference != nullptr ? reference->id() : 0),
      created_in_frame_(created_in_frame) {}

bool Landmark::is_observed_by(const KeyFrame* keyframe) const {
  return observations_.contains(const_cast<KeyFrame*>(keyframe));
}

std::optional<std::size_t> Landmark::index_in(const KeyFrame* keyframe) const {
  const auto it = observations_.find(const_cast<KeyFrame*>(keyframe));
  if (it == observations_.end()) {
    return std::nullopt;
  }
  return it->second;
}

bool Landmark::insert_observation(KeyFrame* keyframe, std::size_t index) {
  return observations_.emplace(keyframe, index).second;
}

std::optional<std::size_t> Landmark::remove_observation(KeyFrame* keyframe) {
  const auto it = observations_.find(keyframe);
  if (it == observations_.end()) {
    return std::nullopt;
  }
  const std::size_t index = it->second;
  observations_.erase(it);
  if (reference_ == keyframe) {
    reference_ = observations_.empty() ? nullptr : observations_.begin()->first;
  }
  return index;
}

void Landmark::choose_descriptor(const std::vector<const std::uint8_t*>& descriptors) {
  if (!descriptors.empty()) {
    descriptor_ = distinctive_descriptor(descriptors);
  }
}

}  // namespace stillslam
