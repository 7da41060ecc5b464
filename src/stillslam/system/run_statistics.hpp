#pragma once
// Per-frame records of a run and their summaries (median and p95 per stage), for stats.json.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stillslam/eval/keypoint_errors.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/io/ground_truth_masks.hpp"
#include "stillslam/io/rgbd_dataset.hpp"

namespace stillslam {

struct FrameRecord {
  std::size_t index = 0;
  double timestamp = 0.0;
  TrackingState state = TrackingState::not_initialised;
  bool is_keyframe = false;
  int features = 0;
  std::optional<int> inliers;          // landmarks the final pose solve kept, when tracked on a map
  std::vector<StageTime> stage_times;  // includes "load" and "track_total"
  // Dynamic-feature rejection, when the tracker does it: keypoints rejected, objects seen, and
  // against ground-truth masks when the sequence has them.
  std::optional<int> rejected_keypoints;
  int regions = 0;
  bool dynamic_frame = false;
  std::optional<KeypointConfusion> confusion;
  std::optional<KeypointErrors> errors;          // where the confusion's errors lie (same frames)
  std::optional<EnhancementReport> enhancement;  // blur and deblurring, when measured
  std::optional<LineCounts> lines;               // when the tracker uses line features
};

// A frame's stage times as {"stage": ms, ...} (stats.json's "timings_ms").
[[nodiscard]] nlohmann::json stage_times_json(const std::vector<StageTime>& stage_times);

// One frame as stats.json's "frames" lists it (also the viewer's live frame data).
[[nodiscard]] nlohmann::json frame_record_json(const FrameRecord& frame);

struct TimingSummary {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

// Median and 95th percentile with linear interpolation between order statistics (numpy's default).
TimingSummary summarise(std::vector<double> values);

class RunStatistics {
 public:
  void add(FrameRecord record) { frames_.push_back(std::move(record)); }
  // A frame the tracker never saw: its images could not be used.
  void add_skipped(BadFrame frame) { skipped_.push_back(std::move(frame)); }
  void set_dropped_frames(std::size_t dropped) { dropped_frames_ = dropped; }
  void set_wall_seconds(double seconds) { wall_seconds_ = seconds; }
  // The run was stopped (a signal) before its last frame.
  void set_interrupted(bool interrupted) { interrupted_ = interrupted; }

  [[nodiscard]] const std::vector<FrameRecord>& frames() const { return frames_; }
  [[nodiscard]] const std::vector<BadFrame>& skipped() const { return skipped_; }
  [[nodiscard]] std::size_t dropped_frames() const { return dropped_frames_; }
  [[nodiscard]] double wall_seconds() const { return wall_seconds_; }
  [[nodiscard]] bool interrupted() const { return interrupted_; }
  [[nodiscard]] std::size_t count(TrackingState state) const;
  [[nodiscard]] std::map<std::string, TimingSummary> stage_summaries() const;

  [[nodiscard]] nlohmann::json frames_json() const;
  // Blur over the run (median, p95, ...) and how many frames were deblurred; null when the
  // tracker measures no blur.
  [[nodiscard]] nlohmann::json enhancement_json() const;
  // The tracked frames' pose-solve inliers (median, fewest): null when the tracker counts none.
  [[nodiscard]] nlohmann::json inliers_json() const;
  // The skipped frames: index, timestamp, the bad file and what is wrong with it.
  [[nodiscard]] nlohmann::json skipped_json() const;
  [[nodiscard]] nlohmann::json summary_json() const;
  // Totals of dynamic-feature rejection (null when the tracker does none).
  [[nodiscard]] nlohmann::json dynamics_json() const;

 private:
  std::vector<FrameRecord> frames_;
  std::vector<BadFrame> skipped_;
  std::size_t dropped_frames_ = 0;
  double wall_seconds_ = 0.0;
  bool interrupted_ = false;
};

}  // namespace stillslam
