#pragma once
// Loads items [first, last) in order on a background thread, at most `depth` ahead of the
// consumer (a bounded queue), so decoding overlaps tracking. depth = 0 loads inline on the
// consumer's thread. An exception from loading reaches the consumer at the item that failed,
// after every earlier item; afterwards next() returns nullopt. Destruction stops the thread
// and waits for it (a load in progress finishes first).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>
#include <utility>

namespace stillslam {

template <typename Item>
class BackgroundLoader {
 public:
  using Load = std::function<Item(std::size_t)>;

  BackgroundLoader(Load load, std::size_t first, std::size_t last, std::size_t depth)
      : load_(std::move(load)), next_index_(first), last_(last), depth_(depth) {
    if (depth_ > 0 && first < last) {
      worker_ = std::jthread([this](const std::stop_token& stop) { produce(stop); });
    } else {
      finished_ = true;  // nothing to load (or inline mode): next() must not wait
    }
  }
  BackgroundLoader(const BackgroundLoader&) = delete;
  BackgroundLoader& operator=(const BackgroundLoader&) = delete;
  ~BackgroundLoader() {
    worker_.request_stop();
    space_.notify_all();
    // worker_ is declared last, so it joins before the queue and the mutex go away.
  }

  // The next item in order, or nullopt after the last one (or after a rethrown error).
  std::optional<Item> next() {
    if (depth_ == 0) {
      return next_inline();
    }
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return !queue_.empty() || finished_; });
    if (!queue_.empty()) {
      Item item = std::move(queue_.front());
      queue_.pop_front();
      space_.notify_one();
      return item;
    }
    if (error_) {
      std::rethrow_exception(std::exchange(error_, nullptr));
    }
    return std::nullopt;
  }

 private:
  std::optional<Item> next_inline() {
    if (failed_ || next_index_ >= last_) {
      return std::nullopt;
    }
    try {
      return load_(next_index_++);
    } catch (...) {
      failed_ = true;
      throw;
    }
  }

  void produce(const std::stop_token& stop) {
    try {
      for (std::size_t index = next_index_; index < last_; ++index) {
        {
          std::unique_lock lock(mutex_);
          if (!space_.wait(lock, stop, [this] { return queue_.size() < depth_; })) {
            break;  // stop requested
          }
        }
        Item item = load_(index);  // outside the lock: this is the slow part
        std::scoped_lock lock(mutex_);
        queue_.push_back(std::move(item));
        ready_.notify_one();
      }
    } catch (...) {
      std::scoped_lock lock(mutex_);
      error_ = std::current_exception();
    }
    std::scoped_lock lock(mutex_);
    finished_ = true;
    ready_.notify_all();
  }

  Load load_;
  std::size_t next_index_;  // inline mode only; the worker owns its own counter
  std::size_t last_;
  std::size_t depth_;
  bool failed_ = false;  // inline mode: an error ends the sequence

  std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable_any space_;
  std::deque<Item> queue_;
  std::exception_ptr error_;
  bool finished_ = false;

  std::jthread worker_;
};

}  // namespace stillslam
