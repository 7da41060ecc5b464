#pragma once
// The tracking stage: a thin orchestrator over the map initialiser, motion-model and
// reference-keyframe trackers, the local-map tracker, the relocaliser and the keyframe policy,
// with ORB-SLAM2's state machine (not initialised -> ok <-> lost).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/atlas.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/matching/landmark_matcher.hpp"
#include "stillslam/matching/line_landmark_matcher.hpp"
#include "stillslam/tracking/keyframe_policy.hpp"
#include "stillslam/tracking/local_map_tracker.hpp"
#include "stillslam/tracking/map_initializer.hpp"
#include "stillslam/tracking/relocalizer.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

// Where tracking hands its keyframes: local mapping, inline or on its own thread.
class KeyframeSink {
 public:
  KeyframeSink() = default;
  KeyframeSink(const KeyframeSink&) = delete;
  KeyframeSink& operator=(const KeyframeSink&) = delete;
  virtual ~KeyframeSink() = default;

  [[nodiscard]] virtual MapperStatus status() const = 0;
  virtual void interrupt_bundle_adjustment() = 0;
  virtual void insert(KeyFrame* keyframe) = 0;
};

struct TrackingOutcome {
  TrackingState state = TrackingState::not_initialised;
  std::optional<SE3> pose_cw;
  KeyFrame* new_keyframe = nullptr;
  bool relocalised = false;
  int inliers = 0;       // points and lines
  int line_matches = 0;  // segments matched to line landmarks before the final pose solve
  int line_inliers = 0;  // ... and accepted by it
};

// What is needed to rebuild a frame's pose after the map has been optimised: its pose relative
// to its reference keyframe (ORB-SLAM2's mlRelativeFramePoses).
struct FramePoseRecord {
  double timestamp = 0.0;
  KeyFrame* reference = nullptr;
  SE3 pose_relative_to_reference;  // T_camera_reference
  bool lost = false;
};

class Tracker {
 public:
  // `initializer` starts the map (see make_map_initializer).
  Tracker(Map& map, KeyframeDatabase& database, const Vocabulary& vocabulary, KeyframeSink& mapper,
          TrackingSettings settings, std::unique_ptr<MapInitializer> initializer);

  TrackingOutcome track(Frame frame);

  // The map was read from a file: tracking starts lost and relocalises into it.
  void start_in_loaded_map() { state_ = TrackingState::lost; }
  // ORB-SLAM2's localization mode: track against the map, insert no keyframes (so local
  // mapping and loop closing never change it).
  void set_localization_only(bool localization_only) { localization_only_ = localization_only; }
  // Multi-session mapping (ORB-SLAM3's Atlas): lost for `after_lost_frames` consecutive frames,
  // tracking starts a new map in `atlas` (its own initialisation) instead of only trying to
  // relocalise; relocalising into another map of the atlas makes that one active again.
  void start_new_maps(Atlas& atlas, int after_lost_frames) {
    atlas_ = &atlas;
    new_map_after_lost_frames_ = after_lost_frames;
  }

  [[nodiscard]] TrackingState state() const { return state_; }
  [[nodiscard]] int relocalisations() const { return relocalisations_; }
  // The next frame's T_camera_world by the constant-velocity motion model, when it has one
  // (tracking ok after two consecutive tracked frames).
  [[nodiscard]] std::optional<SE3> predicted_pose() const;
  // The same model per second: the twist xi with T_camera(t)_camera(0) = exp(t xi), for what
  // needs the motion within a frame (the blur over its exposure); nullopt as predicted_pose().
  [[nodiscard]] std::optional<Vector6d> predicted_velocity() const;
  [[nodiscard]] const std::vector<FramePoseRecord>& frame_records() const { return records_; }

 private:
  bool initialise(Frame& frame, TrackingOutcome& outcome);
  bool track_with_motion_model(Frame& frame);
  bool track_reference_keyframe(Frame& frame);
  bool relocalise(Frame& frame, TrackingOutcome& outcome);
  void refresh_last_frame();
  void add_temporary_depth_points(Frame& last);
  void add_temporary_depth_lines(Frame& last);
  void replace_fused_landmarks(Frame& frame) const;
  void maybe_insert_keyframe(Frame& frame, TrackingOutcome& outcome);
  void start_new_map();
  [[nodiscard]] std::uint64_t big_changes() const;

  Map& map_;
  KeyframeDatabase& database_;
  const Vocabulary& vocabulary_;
  KeyframeSink& mapper_;
  TrackingSettings settings_;
  LandmarkMatcher motion_matcher_;
  LandmarkMatcher bow_matcher_;
  LineLandmarkMatcher line_matcher_;
  LocalMapTracker local_map_;
  Relocalizer relocalizer_;
  std::unique_ptr<MapInitializer> initializer_;

  TrackingState state_ = TrackingState::not_initialised;
  std::optional<Frame> last_frame_;
  std::optional<SE3> velocity_;       // T_current_last of the last successful step
  double velocity_interval_s_ = 0.0;  // the time that step took
  KeyFrame* reference_keyframe_ = nullptr;
  KeyFrame* last_keyframe_ = nullptr;
  std::uint64_t last_keyframe_frame_ = 0;
  std::uint64_t last_relocalisation_frame_ = 0;
  int relocalisations_ = 0;
  bool localization_only_ = false;
  Atlas* atlas_ = nullptr;  // set by start_new_maps(): multi-session mapping
  int new_map_after_lost_frames_ = 0;
  int lost_frames_ = 0;  // consecutive
  // Depth points of the last frame that never became landmarks (ORB-SLAM2's "visual odometry"
  // points): owned here, valid for one frame.
  std::vector<std::unique_ptr<MapPoint>> temporary_points_;
  std::vector<std::unique_ptr<MapLine>> temporary_lines_;  // the same for line segments
  std::vector<FramePoseRecord> records_;
};

}  // namespace stillslam
