#include "stillslam/tracking/tracker.hpp"

#include <algorithm>

#include "stillslam/tracking/frame_bow.hpp"
#include "stillslam/tracking/keyframe_inserter.hpp"
#include "stillslam/tracking/pose_refinement.hpp"

namespace stillslam {
namespace {

// Matches to temporary landmarks (no keyframe observation) served one pose only.
template <typename Landmark>
void drop_temporary(std::vector<Landmark*>& landmarks) {
  for (auto& landmark : landmarks) {
    if (landmark != nullptr && landmark->observation_count() < 1) {
      landmark = nullptr;
    }
  }
}

// Tells each matched landmark of one kind whether the pose accepted it; forgets the rejected.
template <typename Landmark>
void settle_pose_checks(std::vector<Landmark*>& landmarks, std::vector<bool>& outliers) {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i] != nullptr) {
      landmarks[i]->record_pose_check(!outliers[i]);
    }
    if (outliers[i]) {
      landmarks[i] = nullptr;
      outliers[i] = false;
    }
  }
}

}  // namespace

Tracker::Tracker(Map& map, KeyframeDatabase& database, const Vocabulary& vocabulary,
                 KeyframeSink& mapper, TrackingSettings settings,
                 std::unique_ptr<MapInitializer> initializer)
    : map_(map),
      database_(database),
      vocabulary_(vocabulary),
      mapper_(mapper),
      settings_(std::move(settings)),
      motion_matcher_(settings_.matcher.with_nn_ratio(0.9F)),
      bow_matcher_(settings_.matcher.with_nn_ratio(0.7F)),
      line_matcher_(settings_.lines.matcher),
      local_map_(settings_),
      relocalizer_(settings_),
      initializer_(std::move(initializer)) {}

bool Tracker::initialise(Frame& frame, TrackingOutcome& outcome) {
  const std::vector<KeyFrame*> keyframes = initializer_->initialise(frame);
  if (keyframes.empty()) {
    return false;
  }
  for (KeyFrame* keyframe : keyframes) {
    mapper_.insert(keyframe);
  }
  outcome.new_keyframe = keyframes.back();
  reference_keyframe_ = keyframes.back();
  last_keyframe_ = keyframes.back();
  last_keyframe_frame_ = frame.id();
  return true;
}

void Tracker::replace_fused_landmarks(Frame& frame) const {
  for (auto& point : frame.landmarks) {
    if (point != nullptr && point->replaced_by() != nullptr) {
      MapPoint* replacement = point->replaced_by();
      while (replacement->replaced_by() != nullptr) {
        replacement = replacement->replaced_by();
      }
      point = replacement;
    }
  }
}

void Tracker::add_temporary_depth_points(Frame& last) {
  // The last frame was no keyframe: its nearest unmatched depth keypoints become temporary
  // landmarks so the motion-model search has enough to match (ORB-SLAM2's UpdateLastFrame).
  std::vector<std::pair<float, std::size_t>> by_depth;
  for (std::size_t i = 0; i < last.size(); ++i) {
    if (last.observations().has_depth(i)) {
      by_depth.emplace_back(last.observations().depth[i], i);
    }
  }
  std::sort(by_depth.begin(), by_depth.end());
  const SE3 pose_wc = last.pose()->inverse();
  const auto& features = last.features();
  int points = 0;
  for (const auto& [depth, i] : by_depth) {
    MapPoint* existing = last.landmarks[i];
    if (existing == nullptr || existing->observation_count() < 1) {
      const Eigen::Vector2d pixel(features.undistorted[i].x, features.undistorted[i].y);
      auto point = std::make_unique<MapPoint>(
          0, pose_wc * last.rig().camera.unproject(pixel, depth), nullptr, last.id());
      point->set_descriptor(features.descriptors.row(static_cast<int>(i)));
      last.landmarks[i] = point.get();
      temporary_points_.push_back(std::move(point));
    }
    ++points;
    if (depth > last.rig().close_depth && points > settings_.close_points_per_keyframe) {
      break;
    }
  }
}

void Tracker::add_temporary_depth_lines(Frame& last) {
  // As the points: the last frame's unmatched segments with a 3-D fit become temporary line
  // landmarks for the motion-model search.
  const SE3 pose_wc = last.pose()->inverse();
  const LineObservations& lines = last.observations().lines;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    MapLine* existing = last.line_landmarks[i];
    if ((existing != nullptr && existing->observation_count() > 0) || !lines.from_depth[i]) {
      continue;
    }
    const LineSegment3d world{pose_wc * lines.from_depth[i]->start,
                              pose_wc * lines.from_depth[i]->end};
    auto line = std::make_unique<MapLine>(0, world, nullptr, last.id());
    line->set_descriptor(lines.features.descriptors.row(static_cast<int>(i)));
    last.line_landmarks[i] = line.get();
    temporary_lines_.push_back(std::move(line));
  }
}

void Tracker::refresh_last_frame() {
  Frame& last = *last_frame_;
  // Its reference keyframe may have moved under bundle adjustment since.
  const FramePoseRecord& record = records_.back();
  if (record.reference != nullptr && !record.lost && !record.reference->is_bad()) {
    last.set_pose(record.pose_relative_to_reference * record.reference->pose());
  }
  if (last_keyframe_frame_ != last.id() && last.rig().has_depth()) {
    add_temporary_depth_points(last);
    add_temporary_depth_lines(last);
  }
}

std::optional<SE3> Tracker::predicted_pose() const {
  if (state_ != TrackingState::ok || !velocity_ || !last_frame_ || !last_frame_->pose()) {
    return std::nullopt;
  }
  return *velocity_ * *last_frame_->pose();
}

std::optional<Vector6d> Tracker::predicted_velocity() const {
  if (!predicted_pose() || !(velocity_interval_s_ > 0.0)) {
    return std::nullopt;
  }
  return velocity_->log() / velocity_interval_s_;
}

bool Tracker::track_with_motion_model(Frame& frame) {
  refresh_last_frame();
  frame.set_pose(*velocity_ * *last_frame_->pose());
  frame.clear_landmarks();
  int matches = motion_matcher_.match_last_frame(frame, *last_frame_, settings_.last_frame_radius);
  if (matches < settings_.min_motion_matches) {
    frame.clear_landmarks();
    matches =
        motion_matcher_.match_last_frame(frame, *last_frame_, 2.0F * settings_.last_frame_radius);
  }
  matches += line_matcher_.match_last_frame(frame, *last_frame_);
  if (matches < settings_.min_motion_matches) {
    return false;
  }
  refine_frame_pose(frame, settings_.pose, local_map_.line_terms());
  return discard_outlier_matches(frame) >= settings_.min_pose_inliers;
}

bool Tracker::track_reference_keyframe(Frame& frame) {
  if (reference_keyframe_ == nullptr || reference_keyframe_->is_bad()) {
    return false;
  }
  compute_bow(vocabulary_, frame);
  frame.clear_landmarks();
  if (bow_matcher_.match_by_bow(*reference_keyframe_, frame) < 15) {
    return false;
  }
  frame.set_pose(*last_frame_->pose());
  refine_frame_pose(frame, settings_.pose);
  return discard_outlier_matches(frame) >= settings_.min_pose_inliers;
}

bool Tracker::relocalise(Frame& frame, TrackingOutcome& outcome) {
  compute_bow(vocabulary_, frame);
  const RelocalisationResult result = relocalizer_.relocalise(frame, database_);
  if (!result.success) {
    return false;
  }
  outcome.relocalised = true;
  if (atlas_ != nullptr) {
    atlas_->activate(atlas_->map_of(*result.keyframe), map_.next_keyframe_id());
  }
  ++relocalisations_;
  last_relocalisation_frame_ = frame.id();
  reference_keyframe_ = result.keyframe;
  return true;
}

void Tracker::maybe_insert_keyframe(Frame& frame, TrackingOutcome& outcome) {
  KeyframeContext context;
  context.last_keyframe_frame = last_keyframe_frame_;
  context.last_relocalisation_frame = last_relocalisation_frame_;
  context.inliers = outcome.inliers;
  {
    const auto lock = map_.read_lock();
    context.keyframes_in_map = map_.keyframe_count();
    const int min_observations = context.keyframes_in_map <= 2 ? 2 : 3;
    context.reference_tracked_landmarks =
        reference_keyframe_ != nullptr ? reference_keyframe_->tracked_landmarks(min_observations)
                                       : 0;
  }
  const KeyframeDecision decision =
      decide_keyframe(frame, context, mapper_.status(), settings_.keyframes);
  if (decision == KeyframeDecision::skip) {
    return;
  }
  if (decision == KeyframeDecision::insert_after_interrupting_mapping) {
    mapper_.interrupt_bundle_adjustment();
  }
  compute_bow(vocabulary_, frame);
  KeyframeInsertion insertion;
  {
    const auto lock = map_.write_lock();
    insertion = insert_keyframe(map_, frame, settings_.close_points_per_keyframe);
    insertion.new_lines = add_lines_from_depth(map_, *insertion.keyframe, frame);
  }
  mapper_.insert(insertion.keyframe);
  outcome.new_keyframe = insertion.keyframe;
  reference_keyframe_ = insertion.keyframe;
  last_keyframe_ = insertion.keyframe;
  last_keyframe_frame_ = frame.id();
}

std::uint64_t Tracker::big_changes() const {
  const auto lock = map_.read_lock();
  return map_.big_changes();
}

void Tracker::start_new_map() {
  {
    const auto lock = map_.read_lock();
    atlas_->start_map(map_.next_keyframe_id());
  }
  state_ = TrackingState::not_initialised;
  last_frame_.reset();
  velocity_.reset();
  reference_keyframe_ = nullptr;
  last_keyframe_ = nullptr;
  lost_frames_ = 0;
}

TrackingOutcome Tracker::track(Frame frame) {
  TrackingOutcome outcome;
  bool ok = false;
  // The map as the frame was tracked against it: in real time, loop closing on the mapping
  // thread may move it (a loop or merge correction) between the tracking and the end of this
  // function, while the frame's pose stays in the map as it was.
  std::uint64_t changes_when_tracked = 0;
  std::optional<SE3> reference_inverse_when_tracked;  // T_world_reference then
  if (atlas_ != nullptr && state_ == TrackingState::lost &&
      lost_frames_ >= new_map_after_lost_frames_) {
    start_new_map();
  }
  if (state_ == TrackingState::ok && last_frame_ &&
      frame.timestamp() - last_frame_->timestamp() > settings_.max_frame_gap_s) {
    state_ = TrackingState::lost;  // frames are missing: relocalise (see max_frame_gap_s)
  }
  const bool previous_tracked = state_ == TrackingState::ok;
  if (state_ == TrackingState::not_initialised) {
    ok = initialise(frame, outcome);
    if (ok) {
      state_ = TrackingState::ok;
      outcome.inliers = static_cast<int>(frame.matched_landmarks());
    }
  } else {
    const auto lock = map_.read_lock();
    if (state_ == TrackingState::ok) {
      replace_fused_landmarks(*last_frame_);
      const bool just_relocalised = frame.id() < last_relocalisation_frame_ + 2;
      if (velocity_ && !just_relocalised) {
        ok = track_with_motion_model(frame);
      }
      if (!ok) {
        ok = track_reference_keyframe(frame);
      }
    } else {
      ok = relocalise(frame, outcome);
    }
    if (ok) {
      frame.reference_keyframe = reference_keyframe_;
      const bool just_relocalised = frame.id() < last_relocalisation_frame_ + 2;
      const LocalMapResult local =
          local_map_.track(frame, just_relocalised ? 5.0F : settings_.local_map_radius);
      if (frame.reference_keyframe != nullptr) {
        reference_keyframe_ = frame.reference_keyframe;
      }
      const auto recent = static_cast<std::uint64_t>(settings_.keyframes.max_frames);
      const int required =
          last_relocalisation_frame_ > 0 && frame.id() < last_relocalisation_frame_ + recent
              ? 50
              : settings_.min_local_map_inliers;
      outcome.inliers = local.inliers;
      outcome.line_inliers = local.line_inliers;
      ok = local.inliers >= required;
    }
    changes_when_tracked = map_.big_changes();
    if (reference_keyframe_ != nullptr) {
      reference_inverse_when_tracked = reference_keyframe_->pose_inverse();
    }
  }

  if (state_ != TrackingState::not_initialised || ok) {
    state_ = ok ? TrackingState::ok : TrackingState::lost;
  }
  lost_frames_ = state_ == TrackingState::lost ? lost_frames_ + 1 : 0;
  if (ok) {
    // The motion model needs two consecutive tracked frames (not the frame before a loss).
    if (previous_tracked && last_frame_ && last_frame_->pose()) {
      velocity_ = *frame.pose() * last_frame_->pose()->inverse();
      velocity_interval_s_ = frame.timestamp() - last_frame_->timestamp();
    } else {
      velocity_.reset();
    }
    drop_temporary(frame.landmarks);
    drop_temporary(frame.line_landmarks);
    temporary_points_.clear();
    temporary_lines_.clear();
    // The map's first keyframe made its lines rather than matching them.
    outcome.line_matches = outcome.new_keyframe ? 0 : static_cast<int>(frame.matched_lines());
    const bool map_moved_since_tracking =
        reference_inverse_when_tracked && big_changes() != changes_when_tracked;
    // A frame tracked against the map before a correction moved it would make a keyframe in the
    // old frame: the next frame, tracked in the corrected map, may become one instead.
    if (!outcome.new_keyframe && !localization_only_ && !map_moved_since_tracking) {
      const std::uint64_t changes_before = big_changes();
      maybe_insert_keyframe(frame, outcome);
      if (outcome.new_keyframe != nullptr && big_changes() != changes_before) {
        // A loop or a merge moved the frame's own keyframe (mapping runs in step in
        // deterministic mode): the frame goes with it, or its pose stays where it was before.
        const auto lock = map_.read_lock();
        frame.set_pose(outcome.new_keyframe->pose());
      }
    }
    settle_pose_checks(frame.landmarks, frame.outliers);
    settle_pose_checks(frame.line_landmarks, frame.line_outliers);
    outcome.pose_cw = frame.pose();
  } else {
    velocity_.reset();
    temporary_points_.clear();
    temporary_lines_.clear();
    frame.clear_landmarks();
  }
  outcome.state = state_;

  FramePoseRecord record;
  record.timestamp = frame.timestamp();
  record.lost = !ok;
  record.reference = reference_keyframe_;
  if (ok && reference_keyframe_ != nullptr) {
    const auto lock = map_.read_lock();
    // Relative to the reference as it was when the frame was tracked (unless the frame made a
    // new reference keyframe): the pose is in that map, and the reference carries it through
    // whatever correction has moved the map since.
    const SE3 reference_inverse = outcome.new_keyframe == nullptr && reference_inverse_when_tracked
                                      ? *reference_inverse_when_tracked
                                      : reference_keyframe_->pose_inverse();
    record.pose_relative_to_reference = *frame.pose() * reference_inverse;
  }
  records_.push_back(record);
  if (ok || !last_frame_) {
    last_frame_ = std::move(frame);
  }
  return outcome;
}

}  // namespace stillslam
