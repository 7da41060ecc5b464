#pragma once
// The latest frame and map snapshots, between the tracking thread (writer) and the server's
// threads (readers). A slot holds one value: publishing replaces it, so the writer never waits
// for a reader and an old snapshot nobody fetched is dropped. Versions count publications, so a
// reader can wait for something newer than what it sent.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>

#include "stillslam/viewer/snapshots.hpp"

namespace stillslam {

struct SnapshotVersions {
  std::uint64_t frame = 0;
  std::uint64_t map = 0;
  bool finished = false;  // the run ended: nothing newer will come

  bool operator==(const SnapshotVersions&) const = default;
};

class SnapshotBoard {
 public:
  void publish_frame(std::shared_ptr<const FrameSnapshot> frame);
  void publish_map(std::shared_ptr<const MapSnapshot> map);
  // Marks the run over and wakes every waiting reader.
  void finish();

  [[nodiscard]] std::shared_ptr<const FrameSnapshot> frame() const;
  [[nodiscard]] std::shared_ptr<const MapSnapshot> map() const;
  [[nodiscard]] SnapshotVersions versions() const;
  // Returns when the versions differ from `seen`, or after `timeout` with them unchanged.
  [[nodiscard]] SnapshotVersions wait_for_change(const SnapshotVersions& seen,
                                                 std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::shared_ptr<const FrameSnapshot> frame_;
  std::shared_ptr<const MapSnapshot> map_;
  SnapshotVersions versions_;
};

}  // namespace stillslam
