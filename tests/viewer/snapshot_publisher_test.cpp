// What the tracking thread publishes for the viewer: frame and map snapshots at no more than
// Viewer.framesPerSecond / Viewer.mapsPerSecond, the frames in between still in the timing
// strip, and a map snapshot that is due never lost. Frames are played on a clock of the test's.
#include "stillslam/viewer/snapshot_publisher.hpp"

#include <gtest/gtest.h>

namespace stillslam {
namespace {

class MapTracker final : public RgbdTracker {
 public:
  [[nodiscard]] std::string name() const override { return "map"; }
  TrackingResult track(const RgbdFrame& /*frame*/) override { return {}; }
  [[nodiscard]] Trajectory keyframe_trajectory() const override { return {}; }
  [[nodiscard]] std::optional<MapView> map_view() const override {
    MapView view;
    view.landmarks = {Eigen::Vector3f(0, 0, 1)};
    return view;
  }
};

class SnapshotPublisherTest : public ::testing::Test {
 protected:
  // Frame `index` at `seconds`, a keyframe when asked.
  void play(SnapshotPublisher& publisher, std::size_t index, double seconds, bool keyframe) {
    now_s_ = seconds;
    RgbdFrame frame;
    frame.index = index;
    TrackingResult result;
    result.state = TrackingState::ok;
    result.pose = SE3();
    result.is_keyframe = keyframe;
    FrameRecord record;
    record.index = index;
    record.stage_times = {{"tracking", static_cast<double>(index)}};
    publisher.frame_tracked(frame, result, record, tracker_);
  }

  [[nodiscard]] SecondsClock clock() {
    return [this] { return now_s_; };
  }

  SnapshotBoard board_;
  ViewerSettings settings_;
  MapTracker tracker_;
  double now_s_ = 0.0;
};

TEST_F(SnapshotPublisherTest, PublishesFramesAtMostAtItsRateWithTheSkippedFramesTimings) {
  settings_.frames_per_second = 8;
  SnapshotPublisher publisher(board_, settings_, clock());
  std::vector<std::size_t> seen_skipped;
  std::uint64_t version = 0;
  // One second of a 32 Hz camera (times a double holds exactly).
  for (std::size_t i = 0; i < 32; ++i) {
    play(publisher, i, 10.0 + static_cast<double>(i) / 32.0, false);
    if (board_.versions().frame != version) {
      version = board_.versions().frame;
      EXPECT_EQ(board_.frame()->record["index"], i);
      for (const auto& stage_times : board_.frame()->skipped_stage_times) {
        seen_skipped.push_back(static_cast<std::size_t>(stage_times.at(0).ms));
      }
      seen_skipped.push_back(i);
    }
  }
  // 125 ms apart: frames 0, 4, 8, ... 28.
  EXPECT_EQ(board_.versions().frame, 8U);
  // Every frame's timings reached the page, in order, once.
  ASSERT_EQ(seen_skipped.size(), 29U);  // the last three wait for the next snapshot
  for (std::size_t i = 0; i < seen_skipped.size(); ++i) {
    EXPECT_EQ(seen_skipped[i], i);
  }
}

TEST_F(SnapshotPublisherTest, PublishesMapsAtMostAtItsRateAndKeepsADueOne) {
  settings_.maps_per_second = 2;
  settings_.map_every_frames = 1000;
  SnapshotPublisher publisher(board_, settings_, clock());
  // A keyframe at every frame for one second: 2 map snapshots (frames 0 and 16), not 32.
  for (std::size_t i = 0; i < 32; ++i) {
    play(publisher, i, static_cast<double>(i) / 32.0, true);
  }
  EXPECT_EQ(board_.versions().map, 2U);
  EXPECT_EQ(board_.map()->frame_index, 16U);
  // A keyframe inserted too soon after a snapshot is published by the first frame allowed, even
  // when that frame is no keyframe.
  play(publisher, 32, 0.75, true);
  EXPECT_EQ(board_.versions().map, 2U);
  play(publisher, 33, 1.0, false);
  EXPECT_EQ(board_.versions().map, 3U);
  EXPECT_EQ(board_.map()->frame_index, 33U);
  EXPECT_EQ(board_.map()->map.landmarks.size(), 1U);
  // Nothing due: no snapshot, however long it has been.
  play(publisher, 34, 5.0, false);
  EXPECT_EQ(board_.versions().map, 3U);
}

}  // namespace
}  // namespace stillslam
