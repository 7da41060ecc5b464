#pragma once
// Follows every frame from the dataset through the tracker: frame source -> tracker -> records.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stop_token>
#include <vector>

#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/io/frame_sequence.hpp"
#include "stillslam/io/ground_truth_masks.hpp"
#include "stillslam/system/frame_observer.hpp"
#include "stillslam/system/run_statistics.hpp"

namespace stillslam {

struct RunOptions {
  std::size_t first_frame = 0;            // frames before it are not read
  std::optional<std::size_t> max_frames;  // N frames from first_frame only
  std::optional<double> playback_rate;    // feed at R x recorded time, dropping frames
  std::size_t prefetch_frames = 4;        // sequential mode only
  // A frame whose images cannot be used (missing, truncated, wrong size or type) is skipped
  // and reported, or ends the run with its error.
  BadFramePolicy bad_frames = BadFramePolicy::skip;
  // Requested (SIGINT, SIGTERM): the run ends after the current frame, with what it has.
  std::stop_token stop;
  // Scores the tracker's dynamic-keypoint rejection per frame when given.
  std::optional<GroundTruthMasks> ground_truth_masks;
  // When set, a PNG per frame of the kept and rejected keypoints goes here.
  std::filesystem::path rejection_pictures;
  // Told of every tracked frame, in this order (the viewer, the report's thumbnails); not owned.
  std::vector<FrameObserver*> observers;
};

struct RunOutput {
  Trajectory trajectory;  // one pose per frame the tracker returned a pose for
  Trajectory keyframes;
  RunStatistics statistics;
  std::map<std::string, double> tracker_counters;
  std::optional<MapView> map;  // the final map, for trackers that build one
};

// Called after each frame with (frames handled, frames in the run).
using ProgressCallback = std::function<void(std::size_t, std::size_t)>;

// Throws Error when every frame of the run was skipped (nothing to track) and when
// options.first_frame is not a frame of the dataset.
RunOutput run_sequence(const FrameSequence& dataset, RgbdTracker& tracker,
                       const RunOptions& options, const ProgressCallback& progress = {});

}  // namespace stillslam
