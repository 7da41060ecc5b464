#pragma once
// The system's side of the viewer: after a tracked frame it puts a frame snapshot on the board
// (at most Viewer.framesPerSecond a second), and after a keyframe insertion (or every
// Viewer.mapEveryFrames frames) a map snapshot (at most Viewer.mapsPerSecond a second; one that
// is due waits for the next frame allowed). It runs on the tracking thread, so it copies only
// what is cheap (shared images, keypoint lists, the map's geometry under its read lock), and
// only at those rates; drawing and encoding happen in the server's threads when a page asks.
// What publishing costs per frame is recorded for the run's log.
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "stillslam/system/frame_observer.hpp"
#include "stillslam/viewer/snapshot_board.hpp"
#include "stillslam/viewer/viewer_settings.hpp"

namespace stillslam {

struct PublishingCost {
  TimingSummary frame_ms;  // per frame, map snapshots included
  TimingSummary map_ms;    // the map snapshots alone
};

// "viewer: publishing took 0.05 ms per frame (median; p95 0.2), 41 map snapshots 0.8 ms"
[[nodiscard]] std::string describe(const PublishingCost& cost);

// Seconds on a steady clock: the publisher's rates and fps are measured on it.
using SecondsClock = std::function<double()>;
[[nodiscard]] double steady_seconds();

class SnapshotPublisher final : public FrameObserver {
 public:
  // `clock`: a test's own, to play frames at chosen times.
  SnapshotPublisher(SnapshotBoard& board, const ViewerSettings& settings,
                    SecondsClock clock = steady_seconds);

  void frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                     const FrameRecord& record, const RgbdTracker& tracker) override;

  [[nodiscard]] PublishingCost cost() const;

 private:
  void publish_map(std::uint64_t frame_index, const RgbdTracker& tracker);
  double frames_per_second(double now_s);

  SnapshotBoard& board_;
  ViewerSettings settings_;
  SecondsClock clock_;
  std::vector<Eigen::Vector3f> trajectory_;
  std::deque<double> recent_frames_s_;  // steady-clock times of the last second's frames
  std::vector<std::vector<StageTime>> skipped_stage_times_;  // since the last frame snapshot
  double last_frame_s_ = -1e9;                               // when it was published
  double last_map_s_ = -1e9;                                 // and the last map snapshot
  bool map_due_ = false;
  int frames_since_map_ = 0;
  std::vector<double> frame_ms_;
  std::vector<double> map_ms_;
};

}  // namespace stillslam
