#include "stillslam/map/map_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/features/scale_pyramid.hpp"
#include "stillslam/map/keyframe.hpp"

namespace stillslam {

MapPoint::MapPoint(std::uint64_t id, const Eigen::Vector3d& position_world, KeyFrame* reference,
                   std::uint64_t created_in_frame)
    : id_(id),
      position_(position_world),
      reference_(reference),
      first_keyframe_id_(reference != nullptr ? reference->id() : 0),
      created_in_frame_(created_in_frame) {}

void MapPoint::add_observation(KeyFrame* keyframe, std::size_t keypoint) {
  if (!observations_.emplace(keyframe, keypoint).second) {
    return;
  }
  observation_count_ += keyframe->observations().u_right[keypoint] >= 0.0F ? 2 : 1;
}

void MapPoint::erase_observation(KeyFrame* keyframe) {
  const auto it = observations_.find(keyframe);
  if (it == observations_.end()) {
    return;
  }
  observation_count_ -= keyframe->observations().u_right[it->second] >= 0.0F ? 2 : 1;
  observations_.erase(it);
  if (reference_ == keyframe) {
    reference_ = observations_.empty() ? nullptr : observations_.begin()->first;
  }
  if (observation_count_ <= 2) {
    set_bad();
  }
}

bool MapPoint::is_observed_by(const KeyFrame* keyframe) const {
  return observations_.contains(const_cast<KeyFrame*>(keyframe));
}

std::optional<std::size_t> MapPoint::index_in(const KeyFrame* keyframe) const {
  const auto it = observations_.find(const_cast<KeyFrame*>(keyframe));
  if (it == observations_.end()) {
    return std::nullopt;
  }
  return it->second;
}

void MapPoint::compute_distinctive_descriptor() {
  std::vector<const std::uint8_t*> descriptors;
  descriptors.reserve(observations_.size());
  for (const auto& [keyframe, index] : observations_) {
    if (!keyframe->is_bad()) {
      descriptors.push_back(keyframe->features().descriptor(index));
    }
  }
  if (descriptors.empty()) {
    return;
  }
  const std::size_t n = descriptors.size();
  std::vector<int> distances(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int d = hamming_distance(descriptors[i], descriptors[j]);
      distances[i * n + j] = d;
      distances[j * n + i] = d;
    }
  }
  // The descriptor whose median distance to the others is least.
  std::size_t best = 0;
  int best_median = std::numeric_limits<int>::max();
  std::vector<int> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(distances.begin() + static_cast<long>(i * n), n, row.begin());
    std::nth_element(row.begin(), row.begin() + static_cast<long>((n - 1) / 2), row.end());
    const int median = row[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  descriptor_ = cv::Mat(1, 32, CV_8U);
  std::copy_n(descriptors[best], 32, descriptor_.ptr<std::uint8_t>());
}

void MapPoint::update_normal_and_depth() {
  if (observations_.empty() || reference_ == nullptr) {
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
  const auto reference_index = index_in(reference_);
  if (!reference_index) {
    return;
  }
  const double distance = (position_ - reference_->camera_centre()).norm();
  const auto& pyramid = reference_->features().pyramid;
  const int octave = reference_->features().keypoints[*reference_index].octave;
  // Seen at `octave` from `distance`: the same patch is visible from distance * scale(octave)
  // (at level 0) down to the distance where it would need the coarsest level.
  max_distance_ = distance * pyramid.scale(octave);
  min_distance_ = max_distance_ / pyramid.scale(pyramid.levels() - 1);
}

int MapPoint::predict_octave(double distance, const ScalePyramid& pyramid) const {
  const double ratio = max_distance_ / distance;
  int octave = static_cast<int>(std::ceil(std::log(ratio) / pyramid.log_scale_factor()));
  return std::clamp(octave, 0, pyramid.levels() - 1);
}

double MapPoint::found_ratio() const {
  return static_cast<double>(found_.load(std::memory_order_relaxed)) /
         static_cast<double>(std::max(1, visible_.load(std::memory_order_relaxed)));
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
  other->increase_found(found_.load());
  other->increase_visible(visible_.load());
  other->compute_distinctive_descriptor();
}

}  // namespace stillslam
