#pragma once
// Lets another thread end a Ceres solve between iterations (ORB-SLAM's mbAbortBA: the local
// mapper gives up on a bundle adjustment when a new keyframe arrives). The solve stops keeping
// the parameters of its last accepted iteration, each of which already lowered the cost.
#include <atomic>

#include <ceres/iteration_callback.h>

namespace stillslam {

class StopFlagCallback final : public ceres::IterationCallback {
 public:
  explicit StopFlagCallback(const std::atomic<bool>* stop_flag) : stop_flag_(stop_flag) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
    if (stop_flag_ != nullptr && stop_flag_->load(std::memory_order_relaxed)) {
      stopped_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

  [[nodiscard]] bool stopped() const { return stopped_; }

 private:
  const std::atomic<bool>* stop_flag_;
  bool stopped_ = false;
};

}  // namespace stillslam
