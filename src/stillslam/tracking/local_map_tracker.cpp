#include "stillslam/tracking/local_map_tracker.hpp"

#include <map>

#include "stillslam/tracking/pose_refinement.hpp"

namespace stillslam {

LocalMapTracker::LocalMapTracker(const TrackingSettings& settings)
    : settings_(settings), matcher_([&settings] {
        OrbMatcherSettings matcher = settings.matcher;
        matcher.nn_ratio = 0.8F;  // ORB-SLAM2's local-map search ratio
        return matcher;
      }()) {}

void LocalMapTracker::select_local_keyframes(Frame& frame) {
  // Keyframes voting with the landmarks the frame already matched.
  std::map<KeyFrame*, int, ById<KeyFrame>> votes;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    MapPoint* point = frame.landmarks[i];
    if (point == nullptr) {
      continue;
    }
    if (point->is_bad()) {
      frame.landmarks[i] = nullptr;
      continue;
    }
    for (const auto& [keyframe, index] : point->observations()) {
      ++votes[keyframe];
    }
  }
  keyframes_.clear();
  if (votes.empty()) {
    return;
  }
  KeyFrame* best = nullptr;
  int best_votes = 0;
  for (const auto& [keyframe, count] : votes) {
    if (keyframe->is_bad()) {
      continue;
    }
    if (count > best_votes) {
      best_votes = count;
      best = keyframe;
    }
    keyframes_.push_back(keyframe);
    keyframe->track_reference_for_frame = frame.id();
  }
  // Plus the neighbours of those: strongest covisibles, children, parent (ORB-SLAM2).
  const std::size_t voted = keyframes_.size();
  const auto include = [this, &frame](KeyFrame* keyframe) {
    if (keyframe != nullptr && !keyframe->is_bad() &&
        keyframe->track_reference_for_frame != frame.id()) {
      keyframe->track_reference_for_frame = frame.id();
      keyframes_.push_back(keyframe);
      return true;
    }
    return false;
  };
  const auto limit = static_cast<std::size_t>(settings_.max_local_keyframes);
  for (std::size_t k = 0; k < voted && keyframes_.size() < limit; ++k) {
    KeyFrame* keyframe = keyframes_[k];
    for (KeyFrame* neighbour : keyframe->best_covisibles(10)) {
      if (include(neighbour)) {
        break;
      }
    }
    for (KeyFrame* child : keyframe->children()) {
      if (include(child)) {
        break;
      }
    }
    include(keyframe->parent());
  }
  if (best != nullptr) {
    frame.reference_keyframe = best;
  }
}

void LocalMapTracker::collect_local_points(const Frame& frame) {
  points_.clear();
  for (KeyFrame* keyframe : keyframes_) {
    for (MapPoint* point : keyframe->landmarks()) {
      if (point == nullptr || point->is_bad() || point->track_reference_for_frame == frame.id()) {
        continue;
      }
      point->track_reference_for_frame = frame.id();
      points_.push_back(point);
    }
  }
}

LocalMapResult LocalMapTracker::track(Frame& frame, float radius_factor) {
  LocalMapResult result;
  select_local_keyframes(frame);
  collect_local_points(frame);
  result.local_keyframes = keyframes_.size();
  result.local_points = points_.size();

  // Landmarks matched already are visible; they are not searched for again.
  for (MapPoint* point : frame.landmarks) {
    if (point != nullptr) {
      point->increase_visible();
      point->last_frame_seen = frame.id();
    }
  }
  std::vector<LandmarkProjection> visible;
  visible.reserve(points_.size());
  for (MapPoint* point : points_) {
    if (point->last_frame_seen == frame.id()) {
      continue;
    }
    if (auto projection = project_landmark(point, *frame.pose(), frame.rig(), frame.features())) {
      point->increase_visible();
      visible.push_back(*projection);
    }
  }
  if (!visible.empty()) {
    result.matched_by_projection = matcher_.match_local_landmarks(frame, visible, radius_factor);
  }

  refine_frame_pose(frame, settings_.pose);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    MapPoint* point = frame.landmarks[i];
    if (point == nullptr || frame.outliers[i]) {
      continue;
    }
    point->increase_found();
    if (point->observation_count() > 0) {
      ++result.inliers;
    }
  }
  return result;
}

}  // namespace stillslam
