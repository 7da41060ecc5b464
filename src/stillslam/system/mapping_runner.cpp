#include "stillslam/system/mapping_runner.hpp"

namespace stillslam {

void InlineMapping::insert(KeyFrame* keyframe) {
  const Stopwatch clock;
  const MappingReport report = mapper_.process(
      *keyframe, [] { return false; }, nullptr);
  if (on_mapped_) {
    on_mapped_(*keyframe, report);
  }
  elapsed_ms_ += clock.elapsed_ms();
}

ThreadedMapping::ThreadedMapping(LocalMapper& mapper, KeyframeMappedCallback on_mapped)
    : mapper_(mapper),
      on_mapped_(std::move(on_mapped)),
      worker_([this](const std::stop_token& stop) { run(stop); }) {}

ThreadedMapping::~ThreadedMapping() {
  finish();
}

MapperStatus ThreadedMapping::status() const {
  std::scoped_lock lock(mutex_);
  return {queue_.empty() && !busy_, queue_.size()};
}

void ThreadedMapping::insert(KeyFrame* keyframe) {
  {
    std::scoped_lock lock(mutex_);
    queue_.push_back(keyframe);
  }
  abort_ba_ = true;  // a newer keyframe makes the running bundle adjustment stale
  wake_.notify_one();
}

void ThreadedMapping::finish() {
  if (!worker_.joinable()) {
    return;
  }
  {
    std::unique_lock lock(mutex_);
    drained_.wait(lock, [this] { return queue_.empty() && !busy_; });
  }
  worker_.request_stop();
  wake_.notify_one();
  worker_.join();
}

void ThreadedMapping::run(const std::stop_token& stop) {
  while (true) {
    KeyFrame* keyframe = nullptr;
    {
      std::unique_lock lock(mutex_);
      if (!wake_.wait(lock, stop, [this] { return !queue_.empty(); })) {
        return;  // stop requested with nothing left to do
      }
      keyframe = queue_.front();
      queue_.pop_front();
      busy_ = true;
    }
    abort_ba_ = false;
    const MappingReport report = mapper_.process(
        *keyframe,
        [this] {
          std::scoped_lock lock(mutex_);
          return !queue_.empty();
        },
        &abort_ba_);
    if (on_mapped_) {
      on_mapped_(*keyframe, report);
    }
    {
      std::scoped_lock lock(mutex_);
      busy_ = false;
    }
    drained_.notify_all();
  }
}

}  // namespace stillslam
