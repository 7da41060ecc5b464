#include "stillslam/map/map_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "stillslam/features/scale_pyramid.hpp"
#include "stillslam/map/keyframe.hpp"

namespace stillslam {

MapPoint::MapPoint(std::uint64_t id, const Eigen::Vector3d& position_world, KeyFrame* reference,
                   std::uint64_t created_in_frame)
    : Landmark(id, reference, created_in_frame), position_(position_world) {}

void MapPoint::add_observation(KeyFrame* keyframe, std::size_t keypoint) {
  if (!insert_observation(keyframe, keypoint)) {
    return;
  }
  observation_count_ += keyframe->observations().u_right[keypoint] >= 0.0F ? 2 : 1;
}

void MapPoint::erase_observation(KeyFrame* keyframe) {
  const auto index = remove_observation(keyframe);
  if (!index) {
    return;
  }
  observation_count_ -= keyframe->observations().u_right[*index] >= 0.0F ? 2 : 1;
  if (observation_count_ <= 2) {
    set_bad();
  }
}

void MapPoint::compute_distinctive_descriptor() {
  std::vector<const std::uint8_t*> descriptors;
  descriptors.reserve(observations_.size());
  for (const auto& [keyframe, index] : observations_) {
    if (!keyframe->is_bad()) {
      descriptors.push_back(keyframe->features().descriptor(index));
    }
  }
  choose_descriptor(descriptors);
}

void MapPoint::update_normal_and_depth() {
  KeyFrame* reference = reference_keyframe();
  if (observations_.empty() || reference == nullptr) {
    return;
  }
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& [keyframe, index] : observations_) {
    const Eigen::Vector3d ray = position_ - keyframe->camera_centre();
    normal += ray.normalized();
    ++n;
  }
  normal_ = normal / n;
  const auto reference_index = index_in(reference);
  if (!reference_index) {
    return;
  }
  const double distance = (position_ - reference->camera_centre()).norm();
  const auto& pyramid = reference->features().pyramid;
  const int octave = reference->features().keypoints[*reference_index].octave;
  // Seen at `octave` from `distance`: the same patch is visible from distance * scale(octave)
  // (at level 0) down to the distance where it would need the coarsest level.
  max_distance_ = distance * pyramid.scale(octave);
  min_distance_ = max_distance_ / pyramid.scale(pyramid.levels() - 1);
}

void MapPoint::restore_normal_and_depth(const Eigen::Vector3d& normal, double min_distance,
                                        double max_distance) {
  normal_ = normal;
  min_distance_ = min_distance;
  max_distance_ = max_distance;
}

int MapPoint::predict_octave(double distance, const ScalePyramid& pyramid) const {
  const double ratio = max_distance_ / distance;
  int octave = static_cast<int>(std::ceil(std::log(ratio) / pyramid.log_scale_factor()));
  return std::clamp(octave, 0, pyramid.levels() - 1);
}

void MapPoint::set_bad() {
  bad_ = true;
  for (const auto& [keyframe, index] : observations_) {
    keyframe->erase_landmark(index);
  }
  observations_.clear();
  observation_count_ = 0;
}

void MapPoint::replace_with(MapPoint* other) {
  if (other == this || other == nullptr) {
    return;
  }
  const auto observations = observations_;
  observations_.clear();
  bad_ = true;
  replaced_by_ = other;
  for (const auto& [keyframe, index] : observations) {
    if (!other->is_observed_by(keyframe)) {
      keyframe->set_landmark(index, other);
      other->add_observation(keyframe, index);
    } else {
      keyframe->erase_landmark(index);  // the keyframe already sees `other` at another keypoint
    }
  }
  hand_counts_to(*other);
  other->compute_distinctive_descriptor();
}

}  // namespace stillslam
