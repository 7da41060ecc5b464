#include "stillslam/viewer/snapshot_board.hpp"

namespace stillslam {

void SnapshotBoard::publish_frame(std::shared_ptr<const FrameSnapshot> frame) {
  {
    const std::lock_guard lock(mutex_);
    frame_.swap(frame);
    ++versions_.frame;
  }
  changed_.notify_all();
  // `frame` now holds the replaced snapshot: freed here, outside the lock, unless a reader
  // still holds it.
}

void SnapshotBoard::publish_map(std::shared_ptr<const MapSnapshot> map) {
  {
    const std::lock_guard lock(mutex_);
    map_.swap(map);
    ++versions_.map;
  }
  changed_.notify_all();
}

void SnapshotBoard::finish() {
  {
    const std::lock_guard lock(mutex_);
    versions_.finished = true;
  }
  changed_.notify_all();
}

std::shared_ptr<const FrameSnapshot> SnapshotBoard::frame() const {
  const std::lock_guard lock(mutex_);
  return frame_;
}

std::shared_ptr<const MapSnapshot> SnapshotBoard::map() const {
  const std::lock_guard lock(mutex_);
  return map_;
}

SnapshotVersions SnapshotBoard::versions() const {
  const std::lock_guard lock(mutex_);
  return versions_;
}

SnapshotVersions SnapshotBoard::wait_for_change(const SnapshotVersions& seen,
                                                std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return !(versions_ == seen); });
  return versions_;
}

}  // namespace stillslam
