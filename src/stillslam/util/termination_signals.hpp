#pragma once
// SIGINT and SIGTERM as a stop request: a long run ends after its current frame and still writes
// what it has (the trajectory so far), instead of dying with nothing written. A second signal
// ends the process at once (outputs are written atomically, so that leaves no broken file).
//
// The signals are blocked in the constructing thread, and so in every thread it starts later;
// one watcher thread takes them with sigtimedwait, so no handler and no global flag is needed.
// Construct it first thing, before any thread exists (a thread started earlier could still be
// handed the signal and die of it).
#include <atomic>
#include <csignal>
#include <stop_token>
#include <thread>

namespace stillslam {

class TerminationSignals {
 public:
  TerminationSignals();
  ~TerminationSignals();
  TerminationSignals(const TerminationSignals&) = delete;
  TerminationSignals& operator=(const TerminationSignals&) = delete;

  // Requested when the first SIGINT or SIGTERM arrives.
  [[nodiscard]] std::stop_token stop_token() const { return stop_.get_token(); }
  // The signal that asked to stop, 0 while none has.
  [[nodiscard]] int received() const { return received_.load(); }

 private:
  void watch(const std::stop_token& watcher_stop);

  sigset_t signals_{};
  sigset_t previous_mask_{};
  std::stop_source stop_;
  std::atomic<int> received_{0};
  std::jthread watcher_;  // last: starts once everything it uses exists
};

}  // namespace stillslam
