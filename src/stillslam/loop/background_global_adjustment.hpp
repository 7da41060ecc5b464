#pragma once
// The global bundle adjustment after a loop closure, on a thread of its own (ORB-SLAM2 starts
// RunGlobalBundleAdjustment in a new thread): the map is copied under the read lock and solved
// without any lock while tracking and local mapping go on. The solution comes back through
// take_result(); the loop closer applies it on the mapping thread before the next keyframe is
// looked at, when nothing else changes the map, so local mapping never needs pausing.
//
// A new request while a solve runs aborts it (a newer loop made it stale) and starts over from
// a fresh copy; a result that was not taken yet is dropped for the same reason.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "stillslam/mapping/global_bundle_adjustment.hpp"

namespace stillslam {

struct SolvedWholeMap {
  WholeMapProblem solution;
  GlobalBundleAdjustmentReport report;
};

class BackgroundGlobalAdjustment {
 public:
  BackgroundGlobalAdjustment(const Map& map, const BundleAdjustmentOptions& options);
  BackgroundGlobalAdjustment(const BackgroundGlobalAdjustment&) = delete;
  BackgroundGlobalAdjustment& operator=(const BackgroundGlobalAdjustment&) = delete;
  ~BackgroundGlobalAdjustment();  // aborts a running solve

  void request();
  // The latest finished solve not taken yet, for apply_whole_map_solution() under the write lock.
  [[nodiscard]] std::optional<SolvedWholeMap> take_result();
  // Blocks until no solve is requested or running (the end of a run).
  void wait_until_idle();
  [[nodiscard]] int solves_finished() const;
  [[nodiscard]] int solves_aborted() const;

 private:
  void run(const std::stop_token& stop);

  const Map& map_;
  BundleAdjustmentOptions options_;  // stop_flag points at abort_
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable_any idle_;
  bool requested_ = false;
  bool running_ = false;
  std::optional<SolvedWholeMap> result_;
  int finished_ = 0;
  int aborted_ = 0;
  std::atomic<bool> abort_{false};
  std::jthread worker_;  // last: starts after the members it uses
};

}  // namespace stillslam
