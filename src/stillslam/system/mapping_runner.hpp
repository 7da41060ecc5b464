#pragma once
// How keyframes reach local mapping: inline (deterministic: mapping finishes before tracking
// sees the next frame) or through a queue to the mapping thread (real time: tracking never waits
// for bundle adjustment).
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "stillslam/mapping/local_mapper.hpp"
#include "stillslam/tracking/tracker.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

// Called after local mapping finished a keyframe (loop closing hooks in here).
using KeyframeMappedCallback = std::function<void(KeyFrame&, const MappingReport&)>;

class InlineMapping final : public KeyframeSink {
 public:
  InlineMapping(LocalMapper& mapper, KeyframeMappedCallback on_mapped)
      : mapper_(mapper), on_mapped_(std::move(on_mapped)) {}

  [[nodiscard]] MapperStatus status() const override { return {true, 0}; }
  void interrupt_bundle_adjustment() override {}
  void insert(KeyFrame* keyframe) override;
  // Milliseconds spent mapping since the last call (for per-frame stage timings).
  double take_elapsed_ms() { return std::exchange(elapsed_ms_, 0.0); }

 private:
  LocalMapper& mapper_;
  KeyframeMappedCallback on_mapped_;
  double elapsed_ms_ = 0.0;
};

class ThreadedMapping final : public KeyframeSink {
 public:
  ThreadedMapping(LocalMapper& mapper, KeyframeMappedCallback on_mapped);
  ~ThreadedMapping() override;

  [[nodiscard]] MapperStatus status() const override;
  void interrupt_bundle_adjustment() override { abort_ba_ = true; }
  void insert(KeyFrame* keyframe) override;
  // Processes every queued keyframe, then stops the thread.
  void finish();

 private:
  void run(const std::stop_token& stop);

  LocalMapper& mapper_;
  KeyframeMappedCallback on_mapped_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable_any drained_;
  std::deque<KeyFrame*> queue_;
  bool busy_ = false;
  std::atomic<bool> abort_ba_{false};
  std::jthread worker_;  // last: starts after the members it uses
};

}  // namespace stillslam
