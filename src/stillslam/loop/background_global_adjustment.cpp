#include "stillslam/loop/background_global_adjustment.hpp"

namespace stillslam {
namespace {

BundleAdjustmentOptions stoppable_by(BundleAdjustmentOptions options,
                                     const std::atomic<bool>* stop_flag) {
  options.stop_flag = stop_flag;
  return options;
}

}  // namespace

BackgroundGlobalAdjustment::BackgroundGlobalAdjustment(const Map& map,
                                                       const BundleAdjustmentOptions& options)
    : map_(map),
      options_(stoppable_by(options, &abort_)),
      worker_([this](const std::stop_token& stop) { run(stop); }) {}

BackgroundGlobalAdjustment::~BackgroundGlobalAdjustment() {
  abort_ = true;
  worker_.request_stop();
  wake_.notify_one();
}

void BackgroundGlobalAdjustment::request() {
  {
    // Under the lock, so that a solve starting now (which clears the flag under the same lock)
    // is never aborted by the request it serves.
    std::scoped_lock lock(mutex_);
    requested_ = true;
    result_.reset();
    abort_ = true;  // a running solve started from an older map
  }
  wake_.notify_one();
}

std::optional<SolvedWholeMap> BackgroundGlobalAdjustment::take_result() {
  std::scoped_lock lock(mutex_);
  return std::exchange(result_, std::nullopt);
}

void BackgroundGlobalAdjustment::wait_until_idle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return !requested_ && !running_; });
}

int BackgroundGlobalAdjustment::solves_finished() const {
  std::scoped_lock lock(mutex_);
  return finished_;
}

int BackgroundGlobalAdjustment::solves_aborted() const {
  std::scoped_lock lock(mutex_);
  return aborted_;
}

void BackgroundGlobalAdjustment::run(const std::stop_token& stop) {
  while (true) {
    {
      std::unique_lock lock(mutex_);
      if (!wake_.wait(lock, stop, [this] { return requested_; })) {
        return;
      }
      requested_ = false;
      running_ = true;
      abort_ = false;
    }
    SolvedWholeMap solved;
    {
      const auto lock = map_.read_lock();
      solved.solution = whole_map_problem(map_);
    }
    solved.report = solve_whole_map(solved.solution, options_);
    {
      std::scoped_lock lock(mutex_);
      running_ = false;
      if (solved.report.aborted || requested_) {
        ++aborted_;
      } else {
        ++finished_;
        result_ = std::move(solved);
      }
    }
    idle_.notify_all();
  }
}

}  // namespace stillslam
