#include "stillslam/viewer/snapshot_publisher.hpp"

#include <chrono>

#include <fmt/format.h>

#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

SnapshotPublisher::SnapshotPublisher(SnapshotBoard& board, const ViewerSettings& settings,
                                     SecondsClock clock)
    : board_(board), settings_(settings), clock_(std::move(clock)) {}

void SnapshotPublisher::frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                                      const FrameRecord& record, const RgbdTracker& tracker) {
  const Stopwatch clock;
  const double now_s = clock_();
  const double fps = frames_per_second(now_s);
  if (now_s - last_frame_s_ >= 1.0 / settings_.frames_per_second) {
    last_frame_s_ = now_s;
    auto snapshot = std::make_shared<FrameSnapshot>();
    snapshot->record = frame_record_json(record);
    snapshot->pose = result.pose;
    snapshot->frames_per_second = fps;
    snapshot->colour = frame.colour;  // shared: the loader decodes every frame into a new Mat
    snapshot->rejection = result.rejection;
    snapshot->skipped_stage_times = std::move(skipped_stage_times_);
    skipped_stage_times_.clear();
    board_.publish_frame(std::move(snapshot));
  } else {
    skipped_stage_times_.push_back(record.stage_times);
  }
  if (result.pose) {
    trajectory_.push_back(result.pose->translation().cast<float>());
  }
  ++frames_since_map_;
  map_due_ = map_due_ || result.is_keyframe || frames_since_map_ >= settings_.map_every_frames;
  if (map_due_ && now_s - last_map_s_ >= 1.0 / settings_.maps_per_second) {
    last_map_s_ = now_s;
    publish_map(frame.index, tracker);
  }
  frame_ms_.push_back(clock.elapsed_ms());
}

void SnapshotPublisher::publish_map(std::uint64_t frame_index, const RgbdTracker& tracker) {
  const Stopwatch clock;
  frames_since_map_ = 0;
  map_due_ = false;
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->frame_index = frame_index;
  if (auto view = tracker.map_view()) {
    snapshot->map = std::move(*view);
  }
  snapshot->trajectory = trajectory_;
  snapshot->counters = tracker.counters();
  board_.publish_map(std::move(snapshot));
  map_ms_.push_back(clock.elapsed_ms());
}

double SnapshotPublisher::frames_per_second(double now_s) {
  recent_frames_s_.push_back(now_s);
  while (recent_frames_s_.size() > 1 && now_s - recent_frames_s_.front() > 1.0) {
    recent_frames_s_.pop_front();
  }
  const double span = now_s - recent_frames_s_.front();
  return span > 0.0 ? static_cast<double>(recent_frames_s_.size() - 1) / span : 0.0;
}

std::string describe(const PublishingCost& cost) {
  return fmt::format(
      "viewer: publishing took {:.3f} ms per frame (median of {}; p95 {:.3f}), {} map snapshots "
      "{:.3f} ms (median; p95 {:.3f}), on the tracking thread",
      cost.frame_ms.median, cost.frame_ms.count, cost.frame_ms.p95, cost.map_ms.count,
      cost.map_ms.median, cost.map_ms.p95);
}

PublishingCost SnapshotPublisher::cost() const {
  return {summarise(frame_ms_), summarise(map_ms_)};
}

}  // namespace stillslam
