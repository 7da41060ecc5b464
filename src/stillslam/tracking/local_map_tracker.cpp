#include "stillslam/tracking/local_map_tracker.hpp"

#include <map>

#include <opencv2/core.hpp>

namespace stillslam {

LocalMapTracker::LocalMapTracker(const TrackingSettings& settings)
    : settings_(settings),
      matcher_([&settings] {
        OrbMatcherSettings matcher = settings.matcher;
        matcher.nn_ratio = 0.8F;  // ORB-SLAM2's local-map search ratio
        return matcher;
      }()),
      line_matcher_(settings.lines.matcher),
      weighting_(settings.lines.weights) {}

namespace {

// S_d / S_0 of eq 11: the share of the image covered by moving objects' masks.
double dynamic_fraction(const Frame& frame) {
  const cv::Mat& mask = frame.semantics.dynamic_mask;
  return mask.empty() ? 0.0 : static_cast<double>(cv::countNonZero(mask)) / mask.total();
}

// Collects the not-yet-collected landmarks of one kind from a keyframe, marking them.
template <typename Landmark>
void collect(const std::vector<Landmark*>& source, std::uint64_t frame_id,
             std::vector<Landmark*>& out) {
  for (Landmark* landmark : source) {
    if (landmark == nullptr || landmark->is_bad() ||
        landmark->track_reference_for_frame == frame_id) {
      continue;
    }
    landmark->track_reference_for_frame = frame_id;
    out.push_back(landmark);
  }
}

// Matched already (by the motion model): visible, and not searched for again.
template <typename Landmark>
void mark_matched_visible(const std::vector<Landmark*>& matched, std::uint64_t frame_id) {
  for (Landmark* landmark : matched) {
    if (landmark != nullptr) {
      landmark->increase_visible();
      landmark->last_frame_seen = frame_id;
    }
  }
}

// Counts the inliers of one kind with a keyframe observation, and tells each it was found.
template <typename Landmark>
int count_found(const std::vector<Landmark*>& landmarks, const std::vector<bool>& outliers) {
  int inliers = 0;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    Landmark* landmark = landmarks[i];
    if (landmark == nullptr || outliers[i]) {
      continue;
    }
    landmark->increase_found();
    if (landmark->observation_count() > 0) {
      ++inliers;
    }
  }
  return inliers;
}

}  // namespace

LineTerms LocalMapTracker::line_terms() const {
  return {weighting_.weights(), settings_.lines.weights.huber_delta_px};
}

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

void LocalMapTracker::collect_local_landmarks(const Frame& frame) {
  points_.clear();
  lines_.clear();
  for (KeyFrame* keyframe : keyframes_) {
    collect(keyframe->landmarks(), frame.id(), points_);
    collect(keyframe->line_landmarks(), frame.id(), lines_);
  }
}

int LocalMapTracker::match_local_lines(Frame& frame) {
  std::vector<LineProjection> visible;
  for (MapLine* line : lines_) {
    if (line->last_frame_seen == frame.id()) {
      continue;
    }
    if (auto projection = project_line_landmark(line, *frame.pose(), frame.rig(),
                                                frame.features().grid.bounds())) {
      line->increase_visible();
      visible.push_back(*projection);
    }
  }
  return visible.empty() ? 0 : line_matcher_.match(frame, visible);
}

LocalMapResult LocalMapTracker::track(Frame& frame, float radius_factor) {
  LocalMapResult result;
  select_local_keyframes(frame);
  collect_local_landmarks(frame);
  result.local_keyframes = keyframes_.size();
  result.local_points = points_.size();
  result.local_lines = lines_.size();

  mark_matched_visible(frame.landmarks, frame.id());
  mark_matched_visible(frame.line_landmarks, frame.id());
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
  result.matched_by_projection += match_local_lines(frame);

  // Eq 11's image counts are the matches before the solve; the weights only act on frames with
  // matched lines (see refine_frame_pose).
  LineTerms terms = line_terms();
  terms.weights =
      weighting_.add({static_cast<int>(frame.matched_landmarks()),
                      static_cast<int>(frame.matched_lines()), dynamic_fraction(frame)});
  refine_frame_pose(frame, settings_.pose, terms);
  result.line_inliers = count_found(frame.line_landmarks, frame.line_outliers);
  result.inliers = count_found(frame.landmarks, frame.outliers) + result.line_inliers;
  return result;
}

}  // namespace stillslam
