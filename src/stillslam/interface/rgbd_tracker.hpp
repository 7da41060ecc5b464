#pragma once
// What `stillslam run` drives: anything that takes RGB-D frames in order and returns a pose.
// The cv::rgbd odometry baseline (odometry/) and the SLAM system (tracking/, system/) implement
// it; it lives below both and below the report that draws what they return.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/interface/map_view.hpp"
#include "stillslam/interface/tracking_state.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/util/run_length_mask.hpp"

namespace stillslam {

// Wall time of one named stage of one frame, in milliseconds.
struct StageTime {
  std::string stage;
  double ms = 0.0;
};

// What dynamic-feature rejection did with a frame's keypoints (distorted pixels), so a run on a
// sequence with ground-truth masks can score it.
struct KeypointRejection {
  std::vector<cv::Point2f> rejected;
  std::vector<cv::Point2f> kept;
  int regions = 0;  // detected objects the class policy lists
  bool dynamic_frame = false;
  std::vector<cv::Rect2f> boxes;  // those objects' boxes (undistorted pixels), for drawing
  cv::Mat dynamic_mask;           // CV_8U, 255 = moving object; shared, never written
};

// What image enhancement saw and did before the frame's features were found.
struct EnhancementReport {
  double blur = 0.0;  // the blur measure, 0 sharp .. 1 flat (the worse direction)
  double blur_horizontal = 0.0;
  double blur_vertical = 0.0;
  bool enhanced = false;   // the frame was deblurred
  double kernel_px = 0.0;  // the longest predicted blur of its tiles (0 without a motion)
};

// A frame's line segments (trackers with line features): extracted outside the dynamic mask,
// matched to line landmarks, and accepted by the pose solve.
struct LineCounts {
  int extracted = 0;
  int matched = 0;
  int inliers = 0;
};

struct TrackingResult {
  TrackingState state = TrackingState::not_initialised;
  std::optional<SE3> pose;  // T_world_camera, when the tracker has one for this frame
  bool is_keyframe = false;
  int features = 0;  // features (or valid pixels) the tracker used
  // Map landmarks (points and lines) the frame's final pose solve kept, when the tracker tracks
  // against a map: how well a frame was tracked, beyond ok or lost.
  std::optional<int> inliers;
  std::vector<StageTime> stage_times;
  std::optional<KeypointRejection> rejection;    // when the tracker rejects dynamic keypoints
  std::optional<EnhancementReport> enhancement;  // when the tracker measures blur
  std::optional<LineCounts> lines;               // when the tracker uses line features
};

// A keyframe as the map holds it when the run is over, for what is built from the keyframes
// afterwards (the dense map): its final pose and the pixels the dynamics stage called moving.
struct KeyframeRecord {
  double timestamp = 0.0;
  SE3 camera_to_world;
  RunLengthMask dynamic_mask;  // nothing set: no moving object (or no dynamics stage)
};

class RgbdTracker {
 public:
  RgbdTracker() = default;
  RgbdTracker(const RgbdTracker&) = delete;
  RgbdTracker& operator=(const RgbdTracker&) = delete;
  virtual ~RgbdTracker() = default;

  [[nodiscard]] virtual std::string name() const = 0;
  virtual TrackingResult track(const RgbdFrame& frame) = 0;
  // Final keyframe poses (after any global optimisation), camera-to-world.
  [[nodiscard]] virtual Trajectory keyframe_trajectory() const = 0;
  // Every tracked frame's final pose, when the tracker refines poses after the fact (bundle
  // adjustment, loop closing move the keyframes a frame was tracked against); nullopt when the
  // per-frame poses returned by track() are final.
  [[nodiscard]] virtual std::optional<Trajectory> refined_trajectory() const {
    return std::nullopt;
  }
  // The final keyframes with their dynamic masks, when the tracker was asked to keep them (the
  // SLAM system with keep_keyframe_masks); by default the keyframe poses without masks.
  [[nodiscard]] virtual std::vector<KeyframeRecord> keyframe_records() const {
    std::vector<KeyframeRecord> records;
    for (const StampedPose& keyframe : keyframe_trajectory()) {
      records.push_back({keyframe.timestamp, keyframe.pose, {}});
    }
    return records;
  }
  // Named totals for stats.json (keyframes, landmarks, loops closed, ...).
  [[nodiscard]] virtual std::map<std::string, double> counters() const { return {}; }
  // The map's landmarks, keyframes and covisibility now; nullopt for trackers without a map.
  [[nodiscard]] virtual std::optional<MapView> map_view() const { return std::nullopt; }
  // Stops background work; the tracker's results are final afterwards.
  virtual void shutdown() {}
};

}  // namespace stillslam
