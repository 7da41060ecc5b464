#include "stillslam/util/termination_signals.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <ctime>

namespace stillslam {

TerminationSignals::TerminationSignals() {
  sigemptyset(&signals_);
  sigaddset(&signals_, SIGINT);
  sigaddset(&signals_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals_, &previous_mask_);
  watcher_ = std::jthread([this](const std::stop_token& watcher_stop) { watch(watcher_stop); });
}

TerminationSignals::~TerminationSignals() {
  watcher_.request_stop();
  watcher_.join();
  // A signal that arrived after the watcher's last look is still pending: unblocking delivers
  // it with its default action, as if this object had never been there.
  pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
}

void TerminationSignals::watch(const std::stop_token& watcher_stop) {
  // Polled 10 times a second, so the destructor never waits long for this thread.
  const timespec poll{0, 100'000'000};
  while (!watcher_stop.stop_requested()) {
    const int signal = sigtimedwait(&signals_, nullptr, &poll);
    if (signal < 0) {
      continue;  // EAGAIN (timeout) or EINTR
    }
    if (received_.load() == 0) {
      received_.store(signal);
      spdlog::warn(
          "{} received: stopping after this frame and writing what has been tracked "
          "(send it again to quit at once)",
          signal == SIGINT ? "SIGINT" : "SIGTERM");
      stop_.request_stop();
      continue;
    }
    // The second one: die of it, as an unhandled signal would.
    std::signal(signal, SIG_DFL);
    pthread_sigmask(SIG_UNBLOCK, &signals_, nullptr);
    raise(signal);
  }
}

}  // namespace stillslam
