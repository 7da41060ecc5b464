#pragma once
// What tracking learns about a landmark frame by frame, the same for every landmark kind
// (points and lines): how often it should have been seen (visible), how often it was matched
// (found), and how many frames in a row the pose optimisation rejected its match. Local mapping
// culls on these. Atomic: tracking bumps them while mapping reads them.
#include <algorithm>
#include <atomic>

namespace stillslam {

// The statistics as numbers, for map files.
struct VisibilityCounts {
  int visible = 1;
  int found = 1;
  int consecutive_rejections = 0;
};

class LandmarkVisibility {
 public:
  [[nodiscard]] VisibilityCounts counts() const {
    return {visible_.load(std::memory_order_relaxed), found_.load(std::memory_order_relaxed),
            consecutive_rejections_.load(std::memory_order_relaxed)};
  }
  // A landmark read from a map file continues from its saved statistics.
  void restore_counts(const VisibilityCounts& counts) {
    visible_.store(counts.visible, std::memory_order_relaxed);
    found_.store(counts.found, std::memory_order_relaxed);
    consecutive_rejections_.store(counts.consecutive_rejections, std::memory_order_relaxed);
  }
  void increase_visible(int n = 1) { visible_.fetch_add(n, std::memory_order_relaxed); }
  void increase_found(int n = 1) { found_.fetch_add(n, std::memory_order_relaxed); }
  [[nodiscard]] double found_ratio() const {
    return static_cast<double>(found_.load(std::memory_order_relaxed)) /
           static_cast<double>(std::max(1, visible_.load(std::memory_order_relaxed)));
  }
  // Whether tracking's pose optimisation accepted this landmark's match in a frame. A landmark
  // rejected frame after frame no longer agrees with the still scene: it has moved (a pushed
  // chair) and local mapping culls it.
  void record_pose_check(bool inlier) {
    if (inlier) {
      consecutive_rejections_.store(0, std::memory_order_relaxed);
    } else {
      consecutive_rejections_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  [[nodiscard]] int consecutive_rejections() const {
    return consecutive_rejections_.load(std::memory_order_relaxed);
  }

 protected:
  // A landmark fused into another hands it its counts.
  void hand_counts_to(LandmarkVisibility& other) const {
    other.increase_found(found_.load());
    other.increase_visible(visible_.load());
  }

 private:
  std::atomic<int> visible_{1};
  std::atomic<int> found_{1};
  std::atomic<int> consecutive_rejections_{0};
};

}  // namespace stillslam
