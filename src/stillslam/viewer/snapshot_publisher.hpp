#pragma once
// The system's side of the viewer: after every tracked frame it puts a frame snapshot on the
// board, and after a keyframe insertion (or every Viewer.mapEveryFrames frames) a map snapshot.
// It runs on the tracking thread, so it copies only what is cheap (shared images, keypoint
// lists, the map's geometry under its read lock); drawing and encoding happen in the server
// thread when a page asks. What publishing costs per frame is recorded for the run's log.
#include <deque>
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

class SnapshotPublisher final : public FrameObserver {
 public:
  SnapshotPublisher(SnapshotBoard& board, const ViewerSettings& settings);

  void frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                     const FrameRecord& record, const RgbdTracker& tracker) override;

  [[nodiscard]] PublishingCost cost() const;

 private:
  void publish_map(std::uint64_t frame_index, const RgbdTracker& tracker);
  double frames_per_second(double now_s);

  SnapshotBoard& board_;
  ViewerSettings settings_;
  std::vector<Eigen::Vector3f> trajectory_;
  std::deque<double> recent_frames_s_;  // steady-clock times of the last second's frames
  int frames_since_map_ = 0;
  std::vector<double> frame_ms_;
  std::vector<double> map_ms_;
};

}  // namespace stillslam
