#include "stillslam/system/frame_source.hpp"

#include <chrono>

#include "stillslam/io/frame_prefetcher.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

class SequentialFrameSource final : public FrameSource {
 public:
  SequentialFrameSource(const FrameSequence& sequence, FrameRange range, std::size_t prefetch,
                        BadFramePolicy bad_frames)
      : prefetcher_(sequence, range.first, range.end, prefetch, bad_frames) {}

  std::optional<LoadedFrame> next() override { return prefetcher_.next(); }
  [[nodiscard]] std::size_t dropped() const override { return 0; }

 private:
  FramePrefetcher prefetcher_;
};

class PlaybackFrameSource final : public FrameSource {
 public:
  PlaybackFrameSource(const FrameSequence& sequence, FrameRange range, double rate,
                      BadFramePolicy bad_frames)
      : worker_([this, &sequence, range, rate, bad_frames](const std::stop_token& stop) {
          produce(stop, sequence, range, rate, bad_frames);
        }) {}

  ~PlaybackFrameSource() override { worker_.request_stop(); }

  std::optional<LoadedFrame> next() override {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return slot_.has_value() || finished_; });
    if (slot_) {
      std::optional<LoadedFrame> frame = std::move(slot_);
      slot_.reset();
      return frame;
    }
    if (error_) {
      std::rethrow_exception(std::exchange(error_, nullptr));
    }
    return std::nullopt;
  }

  [[nodiscard]] std::size_t dropped() const override {
    std::scoped_lock lock(mutex_);
    return dropped_;
  }

 private:
  void produce(const std::stop_token& stop, const FrameSequence& dataset, FrameRange range,
               double rate, BadFramePolicy bad_frames) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const double first_timestamp = dataset.timestamp(range.first);
    try {
      for (std::size_t index = range.first; index < range.end && !stop.stop_requested(); ++index) {
        const double offset_s = (dataset.timestamp(index) - first_timestamp) / rate;
        const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(offset_s));
        {
          std::unique_lock lock(mutex_);
          wake_.wait_until(lock, stop, due, [] { return false; });
        }
        LoadedFrame frame = dataset.load(index, bad_frames);
        std::scoped_lock lock(mutex_);
        if (slot_) {
          ++dropped_;  // the tracker was still busy with an older frame
        }
        slot_ = std::move(frame);
        ready_.notify_one();
      }
    } catch (...) {
      std::scoped_lock lock(mutex_);
      error_ = std::current_exception();
    }
    std::scoped_lock lock(mutex_);
    finished_ = true;
    ready_.notify_one();
  }

  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable_any wake_;  // interruptible by the stop token
  std::optional<LoadedFrame> slot_;
  std::size_t dropped_ = 0;
  bool finished_ = false;
  std::exception_ptr error_;
  std::jthread worker_;  // last: starts after every member it uses exists
};

}  // namespace

std::unique_ptr<FrameSource> make_sequential_source(const FrameSequence& sequence, FrameRange range,
                                                    std::size_t prefetch,
                                                    BadFramePolicy bad_frames) {
  return std::make_unique<SequentialFrameSource>(sequence, range, prefetch, bad_frames);
}

std::unique_ptr<FrameSource> make_playback_source(const FrameSequence& sequence, FrameRange range,
                                                  double rate, BadFramePolicy bad_frames) {
  if (!(rate > 0.0)) {
    throw Error("--playback-rate must be positive, got " + std::to_string(rate));
  }
  return std::make_unique<PlaybackFrameSource>(sequence, range, rate, bad_frames);
}

}  // namespace stillslam
