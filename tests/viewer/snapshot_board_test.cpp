// The latest-value board between the tracking thread and the server: publishing replaces,
// never waits for readers, and readers wake on what they have not seen.
#include "stillslam/viewer/snapshot_board.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace stillslam {
namespace {

std::shared_ptr<FrameSnapshot> frame_numbered(int index) {
  auto frame = std::make_shared<FrameSnapshot>();
  frame->record = {{"index", index}};
  return frame;
}

TEST(SnapshotBoard, KeepsOnlyTheLatestAndCountsPublications) {
  SnapshotBoard board;
  EXPECT_EQ(board.frame(), nullptr);
  for (int i = 0; i < 5; ++i) {
    board.publish_frame(frame_numbered(i));
  }
  EXPECT_EQ(board.frame()->record["index"], 4);
  EXPECT_EQ(board.versions().frame, 5U);
  EXPECT_EQ(board.versions().map, 0U);
}

TEST(SnapshotBoard, AReaderKeepsItsSnapshotWhileNewOnesArrive) {
  SnapshotBoard board;
  board.publish_frame(frame_numbered(1));
  const auto held = board.frame();
  board.publish_frame(frame_numbered(2));
  EXPECT_EQ(held->record["index"], 1);
  EXPECT_EQ(held.use_count(), 1);  // the board dropped it; only the reader holds it
}

TEST(SnapshotBoard, AWaitingReaderWakesOnAPublicationAndOnTheEnd) {
  SnapshotBoard board;
  const SnapshotVersions seen = board.versions();
  std::thread writer([&board] { board.publish_map(std::make_shared<MapSnapshot>()); });
  // Long timeout: the wait ends on the publication (or, had it already come, at once).
  const SnapshotVersions after = board.wait_for_change(seen, std::chrono::minutes(1));
  writer.join();
  EXPECT_EQ(after.map, 1U);
  std::thread finisher([&board] { board.finish(); });
  const SnapshotVersions ended = board.wait_for_change(after, std::chrono::minutes(1));
  finisher.join();
  EXPECT_TRUE(ended.finished);
}

TEST(SnapshotBoard, AWaitWithNothingNewReturnsTheSameVersions) {
  SnapshotBoard board;
  board.publish_frame(frame_numbered(1));
  const SnapshotVersions seen = board.versions();
  EXPECT_EQ(board.wait_for_change(seen, std::chrono::milliseconds(1)), seen);
}

}  // namespace
}  // namespace stillslam
